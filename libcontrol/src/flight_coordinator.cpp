#include "swarm/control/flight_coordinator.hpp"

#include <algorithm>
#include <iterator>

namespace swarm::control {
namespace {

constexpr auto kPoll = std::chrono::milliseconds(20);  // conditions the driver does not signal (timeouts, links)

}  // namespace

const char* reason_name(FlightReason reason) {
  switch (reason) {
    case FlightReason::none: return "";
    case FlightReason::start_failed: return "start_failed";
    case FlightReason::leader_lost: return "leader_lost";
    case FlightReason::completed: return "completed";
  }
  return "";
}

FlightCoordinator::FlightCoordinator(FlightMission& mission, MissionTiming timing)
    : mission_(mission), timing_(timing), leader_(mission.formation().origin_id()) {}

bool FlightCoordinator::drone_joined(int drone) {
  if (!mission_.formation().slot(drone) || present_.count(drone)) return false;
  present_.insert(drone);
  changed_ = true;
  // Its link is back (or, absent at the start, it came late): taken back into the loop.
  if (lost_.erase(drone)) {
    mission_.drone_joined(drone);
    if (flying()) back_.insert(drone);
  }
  return true;
}

bool FlightCoordinator::drone_lost(int drone) {
  if (!present_.erase(drone)) return false;
  lost_.insert(drone);
  mission_.drone_lost(drone);
  changed_ = true;
  return true;
}

void FlightCoordinator::positioning_present(bool present) {
  changed_ = changed_ || present != positioning_;
  positioning_ = present;
}

void FlightCoordinator::links_ready(bool ready) {
  changed_ = changed_ || ready != links_;
  links_ = ready;
}

void FlightCoordinator::muster_acknowledged(bool acknowledged) {
  changed_ = changed_ || acknowledged != acknowledged_;
  acknowledged_ = acknowledged;
}

bool FlightCoordinator::muster_answered(int drone) {
  if (!mission_.formation().slot(drone) || !heard_.insert(drone).second) return false;
  changed_ = true;
  return true;
}

bool FlightCoordinator::imu(int drone, int step, const ImuState& state) {
  if (!mission_.formation().slot(drone) || step < step_ || step > mission_.steps()) return false;  // stale, or past the plan
  imu_[step][drone] = state;
  changed_ = true;
  return true;
}

bool FlightCoordinator::leader_track(int round, const LeaderTrack& track) {
  // It must describe the step its round was scheduled at (a stale or future one is dropped).
  if (round != current_.round || track.step != (round - 1) * mission_.steps_per_round()) return false;
  tracks_[round] = track;
  changed_ = true;
  return true;
}

bool FlightCoordinator::estimate(const EstimateReport& report) {
  if (report.round != current_.round || !participants_.count(report.drone)) return false;  // stale, or not asked for
  estimates_[report.drone] = report;
  changed_ = true;
  return true;
}

bool FlightCoordinator::awaited(int id) const { return mission_.present().count(id) && !mission_.catching_up(id); }

bool FlightCoordinator::states_in(int step) const { return late(step).empty(); }

std::vector<int> FlightCoordinator::late(int step) const {
  const auto in = imu_.find(step);
  std::vector<int> out;
  for (int id : present_)
    if (awaited(id) && (in == imu_.end() || !in->second.count(id))) out.push_back(id);
  return out;
}

std::map<int, MemberState> FlightCoordinator::states() const {
  std::map<int, MemberState> out;
  for (int id : mission_.formation().ids()) {
    MemberState s = lost_.count(id) ? MemberState::lost : present_.count(id) ? MemberState::ok : MemberState::absent;
    const bool located = id == leader_ || mission_.estimate(id).has_value();
    if (s == MemberState::ok && !located && current_.round > 0) s = MemberState::unlocated;
    if (mission_.catching_up(id)) s = MemberState::unlocated;  // back, not yet on the mission clock
    out[id] = s;
  }
  return out;
}

FlightCoordinator::Action FlightCoordinator::command(MissionTime now, std::optional<FlightRound> round) {
  Action a{.what = Do::command, .step = step_, .commands = mission_.step(step_), .round = std::move(round), .states_at = states_at_,
           .imu_late = imu_late_};
  imu_.erase(imu_.begin(), imu_.lower_bound(step_));
  ++step_;
  if (step_ < mission_.steps()) {
    stage_ = Stage::pacing;
  } else {
    // The last step flown by everyone: their final poses are then out for scoring.
    stage_ = Stage::ending;
    deadline_ = now + timing_.step_timeout;
  }
  return a;
}

FlightCoordinator::Action FlightCoordinator::next(MissionTime now) {
  changed_ = false;
  if (!started_) started_ = now;
  switch (stage_) {
    case Stage::starting: {
      const bool everyone = present_.size() == mission_.formation().ids().size();
      const bool late_start = now >= *started_ + timing_.start_timeout && present_.count(leader_);
      if (positioning_ && links_ && (everyone || late_start)) {
        for (int id : mission_.formation().ids())
          if (!present_.count(id)) {
            // Flown without from the start; a drone that appears later is taken in as a lost one back.
            lost_.insert(id);
            mission_.drone_lost(id);
            absent_at_start_.push_back(id);
          }
        stage_ = Stage::mustering;
        deadline_ = now + timing_.muster_timeout;
        // The muster (see swarm.idl), as the adjusting mission has it.
        return {.what = Do::muster, .plan = RoundPlan{.round = 0}};
      }
      if (now >= *started_ + 2 * timing_.start_timeout) {
        return finish(1, FlightReason::start_failed);
      }
      return wait_until(now + kPoll);
    }
    case Stage::mustering: {
      const bool answered = acknowledged_ && std::includes(heard_.begin(), heard_.end(), present_.begin(), present_.end());
      if (!answered && now < deadline_) return wait_until(std::min(deadline_, now + kPoll));
      muster_late_ = !answered;
      std::set_difference(present_.begin(), present_.end(), heard_.begin(), heard_.end(), std::back_inserter(unheard_));
      stage_ = Stage::settling;
      deadline_ = now + timing_.muster_settle;
      [[fallthrough]];
    }
    case Stage::settling:
      if (now < deadline_) return wait_until(deadline_);
      t0_ = now;
      stage_ = Stage::pacing;
      [[fallthrough]];
    case Stage::pacing: {
      if (!present_.count(leader_)) {
        return finish(1, FlightReason::leader_lost);
      }
      // The mission clock: step k starts no earlier than k steps of scaled time after the first.
      if (timing_.time_scale > 0.0) {
        const auto step_wall = std::chrono::duration<double>(mission_.dt_s() / timing_.time_scale);
        const MissionTime due = t0_ + std::chrono::duration_cast<MissionTime::duration>(step_wall * step_);
        if (now < due) return wait_until(due);
      }
      stage_ = Stage::states;
      deadline_ = now + timing_.step_timeout;
      [[fallthrough]];
    }
    case Stage::states: {
      // Every awaited drone's state at the start of the step.
      if (!states_in(step_) && now < deadline_) return wait_until(std::min(deadline_, now + kPoll));
      imu_late_ = late(step_);
      if (!imu_late_.empty()) ++late_steps_;
      states_at_ = now;
      if (const auto in = imu_.find(step_); in != imu_.end())
        for (const auto& [id, s] : in->second)
          if (id != leader_) mission_.imu(id, step_, s);
      if (!mission_.emission_step(step_)) return command(now, std::nullopt);
      RoundPlan plan = mission_.plan(step_);
      participants_.clear();
      estimates_.clear();
      for (const auto& [id, b] : plan.participants) participants_.insert(id);
      current_ = FlightRound{.round = plan.round, .step = step_, .emitters = plan.emitters, .participants = static_cast<int>(participants_.size()),
                             .scheduled_at = now};
      stage_ = Stage::collecting;
      deadline_ = now + timing_.round_timeout;
      Action a{.what = Do::schedule, .step = step_, .plan = std::move(plan), .imu_late = imu_late_};
      if (step_ == 0) {
        a.unheard = unheard_;
        a.muster_timeout = muster_late_;
      }
      return a;
    }
    case Stage::collecting: {
      // The leader's track and one estimate per participant (or the timeout).
      const bool in = tracks_.count(current_.round) && estimates_.size() >= participants_.size();
      if (!in && now < deadline_) return wait_until(deadline_);
      current_.late = !in;
      current_.complete_at = now;
      current_.estimates = static_cast<int>(estimates_.size());
      const auto track = tracks_.find(current_.round);
      current_.track = track != tracks_.end();
      if (current_.track) mission_.leader_track(track->second);
      std::vector<EstimateReport> reports;
      for (const auto& [id, r] : estimates_) reports.push_back(r);
      current_.fixes = mission_.estimates(current_.round, reports);
      tracks_.erase(tracks_.begin(), tracks_.lower_bound(current_.round - 2));
      return command(now, current_);
    }
    case Stage::ending:
      if (!states_in(step_) && now < deadline_) return wait_until(std::min(deadline_, now + kPoll));
      return finish(0, FlightReason::completed);
    case Stage::done: break;
  }
  return finish(end_code_, end_);
}

FlightCoordinator::Action FlightCoordinator::finish(int exit_code, FlightReason reason) {
  stage_ = Stage::done;
  end_code_ = exit_code;
  end_ = reason;
  return {.what = Do::finished, .step = step_, .exit_code = exit_code, .reason = reason};
}

}  // namespace swarm::control
