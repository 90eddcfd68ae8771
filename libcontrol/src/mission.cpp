#include "swarm/control/mission.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

namespace swarm::control {
namespace {

using positioning::Vec2;

}  // namespace

std::vector<EstimateReport> reports_for(const RoundEstimates& estimates, const SwarmBelief& participants) {
  std::map<int, EstimateReport> by_drone;
  for (const DroneFix& f : estimates.fixes) {
    EstimateReport r;
    r.drone = f.estimate.drone;
    r.round = estimates.round;
    r.kind = EstimateReport::Kind::fix;
    r.fix = f;
    by_drone[r.drone] = r;
  }
  for (const auto& [id, b] : participants) {
    if (by_drone.count(id)) continue;
    EstimateReport r;
    r.drone = id;
    r.round = estimates.round;
    const auto why = estimates.unlocated.find(id);
    if (b.trusted) r.kind = EstimateReport::Kind::reference;
    else r.code = why != estimates.unlocated.end() ? why->second : "no_measurement";
    by_drone[id] = r;
  }
  for (const auto& [id, n] : estimates.outliers)
    if (const auto it = by_drone.find(id); it != by_drone.end()) it->second.outliers = n;
  std::vector<EstimateReport> out;
  for (auto& [id, r] : by_drone) out.push_back(std::move(r));
  return out;
}

Mission::Mission(Formation formation, AdjustmentConfig config, int max_rounds, MissionTiming timing)
    : controller_(std::move(formation), std::move(config)), timing_(timing), max_rounds_(max_rounds) {
  // Nobody is planned with until they are seen.
  for (int id : controller_.formation().ids()) controller_.remove_drone(id);
}

bool Mission::drone_joined(int drone) {
  if (!controller_.formation().slot(drone)) return false;
  changed_ = true;
  lost_.erase(drone);
  return present_.insert(drone).second;
}

bool Mission::drone_lost(int drone) {
  if (!present_.erase(drone)) return false;
  changed_ = true;
  lost_.insert(drone);
  return true;
}

void Mission::positioning_present(bool present) {
  changed_ = changed_ || positioning_ != present;
  positioning_ = present;
}

void Mission::observer_present(bool present) {
  changed_ = changed_ || observer_ != present;
  observer_ = present;
}

void Mission::links_ready(bool ready) {
  changed_ = changed_ || links_ != ready;
  links_ = ready;
}

void Mission::muster_acknowledged(bool acknowledged) {
  changed_ = changed_ || acknowledged_ != acknowledged;
  acknowledged_ = acknowledged;
}

bool Mission::muster_answered(int drone) {
  if (!heard_.insert(drone).second) return false;
  changed_ = true;
  return true;
}

bool Mission::estimate(const EstimateReport& r) {
  if (stage_ != Stage::collecting || r.round != round_ || !participants_.count(r.drone)) return false;  // stale, or not asked for
  estimates_[r.drone] = r;
  changed_ = true;
  return true;
}

bool Mission::references_present() const {
  const auto& trusted = controller_.config().trusted;
  return std::all_of(trusted.begin(), trusted.end(), [&](int id) { return present_.count(id) > 0; });
}

int Mission::absent() const {
  return static_cast<int>(controller_.formation().ids().size() - present_.size() - lost_.size());
}

void Mission::apply_membership() {
  for (int id : lost_)
    if (planned_.erase(id)) controller_.remove_drone(id);
  for (int id : present_)
    if (planned_.insert(id).second) {
      controller_.add_drone(id);
      if (const auto saved = resumed_.find(id); saved != resumed_.end()) {
        controller_.restore_belief(id, saved->second);  // planned before the restart: not new
        resumed_.erase(saved);
      } else if (round_ > 0) {
        added_.push_back(id);
      }
    }
}

bool Mission::resume(const MissionState& state) {
  // Until round 1 is scheduled: a driver may learn only during the muster that the mission it
  // joined is running (positioning's estimate history arriving after discovery).
  const bool before_round_1 = stage_ == Stage::starting || stage_ == Stage::mustering || stage_ == Stage::settling;
  if (!before_round_1 || round_ != 0 || resuming_ || state.round < 0) return false;
  round_ = state.round;
  emissions_total_ = state.emissions_total;
  converged_ = state.converged;
  if (state.station_until > 0) station_until_ = state.station_until;
  max_rounds_ = std::max(max_rounds_, state.max_rounds);
  resumed_.clear();
  for (const auto& [id, b] : state.beliefs)
    if (controller_.formation().slot(id)) resumed_[id] = b;
  for (int id : state.lost)
    if (controller_.formation().slot(id) && !present_.count(id)) lost_.insert(id);
  resuming_ = true;
  changed_ = true;
  return true;
}

MissionState Mission::snapshot() const {
  MissionState s;
  s.round = round_;
  s.emissions_total = emissions_total_;
  s.beliefs = controller_.belief();
  for (const auto& [id, b] : resumed_) s.beliefs.emplace(id, b);  // saved, not seen again yet
  s.lost = lost_;
  s.converged = converged_;
  s.station_until = station_until_.value_or(0);
  s.max_rounds = max_rounds_;
  s.reported = stage_ != Stage::collecting;
  return s;
}

std::vector<int> Mission::take_added() { return std::exchange(added_, {}); }

MissionPhase Mission::phase() const {
  if (last_report_) return last_report_->phase;
  return round_ == 0 ? MissionPhase::waiting_for_drones : MissionPhase::adjusting;
}

std::map<int, MemberState> Mission::states() const {
  const SwarmBelief& belief = controller_.belief();
  std::map<int, MemberState> out;
  for (int id : controller_.formation().ids()) {
    MemberState s = MemberState::absent;
    if (lost_.count(id)) s = MemberState::lost;
    else if (const auto it = round_states_.find(id); it != round_states_.end() && belief.count(id)) s = it->second;
    else if (belief.count(id)) s = MemberState::unlocated;
    out[id] = s;
  }
  return out;
}

RoundReport Mission::finish_round(MissionTime now) {
  RoundEstimates est;
  est.round = round_;
  round_states_.clear();
  for (int id : participants_) {
    const auto it = estimates_.find(id);
    if (it == estimates_.end()) {
      round_states_[id] = MemberState::unlocated;
      ++est.rejected["no_estimate"];
      continue;
    }
    const EstimateReport& e = it->second;
    if (e.outliers > 0) est.outliers[id] = e.outliers;
    switch (e.kind) {
      case EstimateReport::Kind::fix:
        est.fixes.push_back(e.fix);
        est.cooperative = est.cooperative || e.fix.cooperative;
        round_states_[id] = MemberState::ok;
        break;
      case EstimateReport::Kind::reference:
        round_states_[id] = MemberState::ok;
        break;
      case EstimateReport::Kind::failed:
        round_states_[id] = MemberState::unlocated;
        ++est.rejected[e.code];
        break;
    }
  }
  RoundReport report;
  report.round = round_;
  report.emitters = emitters_;
  report.outcome = controller_.apply(est);
  // Every participant gets a command (zero = hold), so each drone knows its round is over.
  for (int id : participants_) report.commands[id] = Vec2::Zero();
  for (const MotionCommand& c : report.outcome.commands)
    if (participants_.count(c.drone)) report.commands[c.drone] = c.displacement;
  report.estimates_received = static_cast<int>(estimates_.size());
  report.participants = static_cast<int>(participants_.size());
  report.latency_ms = std::chrono::duration<double, std::milli>(now - scheduled_at_).count();
  report.plan_ms = plan_ms_;

  apply_membership();  // lost drones leave the plan, late ones join it, from the next round on
  // A drone that joined during the round is not converged, whatever the round said.
  const auto& belief = controller_.belief();
  const bool converged = report.outcome.converged && !belief.empty() &&
                         std::all_of(belief.begin(), belief.end(), [&](const auto& kv) { return controller_.settled(kv.second); });
  converged_ = converged;
  const bool references = references_present();
  report.phase = MissionPhase::adjusting;
  if (!references) report.phase = MissionPhase::failed;
  else if (converged && absent() == 0) report.phase = MissionPhase::converged;
  else if (round_ >= max_rounds_) report.phase = MissionPhase::failed;
  report.states = states();
  report.unlocated = static_cast<int>(std::count_if(round_states_.begin(), round_states_.end(),
                                                    [](const auto& kv) { return kv.second == MemberState::unlocated; }));
  report.emissions_total = emissions_total_;
  report.lost = static_cast<int>(lost_.size());
  report.absent = absent();
  last_report_ = report;
  return report;
}

const char* reason_name(MissionReason reason) {
  switch (reason) {
    case MissionReason::none: return "";
    case MissionReason::start_failed: return "start_failed";
    case MissionReason::muster_timeout: return "muster_timeout";
    case MissionReason::keeping_station: return "keeping_station";
    case MissionReason::holding: return "holding";
    case MissionReason::converged: return "converged";
    case MissionReason::references_lost: return "references_lost";
    case MissionReason::max_rounds: return "max_rounds";
    case MissionReason::join_timeout: return "join_timeout";
    case MissionReason::station_kept: return "station_kept";
    case MissionReason::done: return "done";
  }
  return "";
}

std::string reason_text(MissionReason reason) {
  switch (reason) {
    case MissionReason::muster_timeout: return "muster_timeout: some readers did not acknowledge the round-0 schedule; starting anyway";
    case MissionReason::keeping_station: return "keeping station: converged; silent while every predicted error stays below quiet_below_m";
    case MissionReason::holding: return "holding: converged; waiting for absent drones before the next round";
    default: return reason_name(reason);
  }
}

Mission::Action Mission::next(MissionTime now) {
  changed_ = false;
  if (!started_) started_ = now;
  constexpr auto kPoll = std::chrono::milliseconds(20);  // conditions the driver does not signal (timeouts)
  switch (stage_) {
    case Stage::starting: {
      const MissionTime start_deadline = *started_ + timing_.start_timeout;
      const bool everyone = present_.size() == controller_.formation().ids().size();
      const bool observed = !observer_required_ || observer_ || now >= start_deadline;
      if (positioning_ && links_ && observed && (everyone || (now >= start_deadline && references_present()))) {
        // The muster: a round-0 plan that nobody acts on. Its acknowledgement by every reader, and
        // positioning's answer to every drone's round-0 measurement, show that every link round 1
        // needs is matched at both ends.
        stage_ = Stage::mustering;
        deadline_ = now + timing_.muster_timeout;
        return {.what = Do::muster, .plan = RoundPlan{.round = 0}};
      }
      if (now >= start_deadline + timing_.join_timeout) {
        stage_ = Stage::done;
        return finish(1, MissionReason::start_failed);
      }
      return wait_until(now + kPoll);
    }
    case Stage::mustering: {
      // Resumed, the drones do not muster again (they mustered for the earlier instance): the
      // acknowledgement alone shows that every reader of the new schedule writer is matched.
      const bool all_heard = resuming_ || std::includes(heard_.begin(), heard_.end(), present_.begin(), present_.end());
      if (!(acknowledged_ && all_heard) && now < deadline_) return wait_until(std::min(deadline_, now + kPoll));
      Action a = wait_until(now + timing_.muster_settle);
      if (!acknowledged_) a.reason = MissionReason::muster_timeout;
      // Resumed, nobody was expected to answer: naming every drone unheard would be a false alarm.
      if (!resuming_) std::set_difference(present_.begin(), present_.end(), heard_.begin(), heard_.end(), std::back_inserter(a.unheard));
      stage_ = Stage::settling;
      deadline_ = a.until;
      return a;
    }
    case Stage::settling:
      if (now < deadline_) return wait_until(deadline_);
      apply_membership();
      join_deadline_ = now + timing_.join_timeout;
      round_start_ = now;
      stage_ = Stage::scheduling;
      [[fallthrough]];
    case Stage::scheduling: {
      if (now < round_start_) return wait_until(round_start_);
      apply_membership();
      // No round without the frame's references (all drones lost, e.g. a restarted formation that
      // has heard nobody yet): silent until they are back, for at most the join timeout.
      if (!references_present()) {
        if (!references_deadline_) references_deadline_ = now + timing_.join_timeout;
        if (now < *references_deadline_) return wait_until(std::min(*references_deadline_, now + kPoll));
        stage_ = Stage::done;
        return finish(1, MissionReason::references_lost, last_report_);
      }
      references_deadline_.reset();
      if (round_ >= max_rounds_) {
        stage_ = Stage::done;
        return finish(1, MissionReason::max_rounds);
      }
      ++round_;
      if (round_ > 1) controller_.drift(1);  // the round period since the last one
      round_start_ = now;
      // Timed on the real clock whatever `now` is: a figure for the logs, not an input to any decision.
      const auto plan_start = std::chrono::steady_clock::now();
      emitters_ = controller_.schedule(round_);
      plan_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - plan_start).count();
      participants_.clear();
      for (const auto& [id, b] : controller_.belief()) participants_.insert(id);
      estimates_.clear();
      emissions_total_ += static_cast<int>(emitters_.size());
      scheduled_at_ = now;
      deadline_ = now + timing_.round_timeout;
      stage_ = Stage::collecting;
      return {.what = Do::schedule, .plan = RoundPlan{.round = round_, .emitters = emitters_, .participants = controller_.belief()}};
    }
    case Stage::collecting: {
      if (estimates_.size() < participants_.size() && now < deadline_) return wait_until(deadline_);
      Action a{.what = Do::report, .report = finish_round(now)};
      const RoundReport& r = *a.report;
      const int keep = controller_.config().keep_station_rounds;
      if (r.phase == MissionPhase::converged && keep > 0 && (!station_until_ || round_ < *station_until_)) {
        if (!station_until_) {
          station_until_ = round_ + keep;
          // A fresh budget after the watch: a round late in it that does not converge may still correct.
          max_rounds_ += *station_until_;
        }
        a.report->phase = MissionPhase::keeping_station;
        last_report_->phase = MissionPhase::keeping_station;
        stage_ = Stage::keeping_station;
        a.reason = MissionReason::keeping_station;
        round_start_ += timing_.round_period;
        return a;
      }
      if (r.phase != MissionPhase::adjusting) {
        stage_ = Stage::done;
        a.what = Do::finished;
        a.exit_code = r.phase == MissionPhase::converged ? 0 : 1;
        a.reason = r.phase == MissionPhase::converged ? MissionReason::converged
                   : !references_present()              ? MissionReason::references_lost
                                                        : MissionReason::max_rounds;
        return a;
      }
      stage_ = converged_ && r.absent > 0 ? Stage::holding : Stage::scheduling;
      if (stage_ == Stage::holding) a.reason = MissionReason::holding;
      round_start_ += timing_.round_period;
      return a;
    }
    case Stage::holding: {
      // Converged but someone has not shown up yet: stay silent (no emissions) until they do.
      apply_membership();
      if (planned_.size() > participants_.size()) {
        stage_ = Stage::scheduling;
        return next(now);
      }
      if (absent() == 0) {
        stage_ = Stage::scheduling;
        return next(now);
      }
      if (!references_present()) {
        stage_ = Stage::done;
        return finish(1, MissionReason::references_lost, last_report_);
      }
      if (now >= join_deadline_ && planned_.size() != participants_.size()) {  // someone was lost meanwhile: fly on
        stage_ = Stage::scheduling;
        return next(now);
      }
      if (now >= join_deadline_) {
        stage_ = Stage::done;
        RoundReport again = *last_report_;
        again.phase = MissionPhase::converged;
        again.commands.clear();
        last_report_ = again;
        return finish(0, MissionReason::join_timeout, again);
      }
      return wait_until(std::min(join_deadline_, now + kPoll));
    }
    case Stage::keeping_station: {
      if (round_ >= *station_until_) {  // the last period was reported (converged): done
        stage_ = Stage::done;
        return finish(0, MissionReason::station_kept);
      }
      if (now < round_start_) return wait_until(round_start_);
      apply_membership();
      // Someone joined, a reference is missing (scheduling waits for it, up to the join timeout), or
      // one more period of drift would take a predicted error past the target: a round (scheduling
      // counts the period and adds its drift). A drone lost meanwhile only leaves the holds.
      const bool joined = !std::includes(participants_.begin(), participants_.end(), planned_.begin(), planned_.end());
      if (joined || !references_present() || !controller_.quiet_after(1)) {
        stage_ = Stage::scheduling;
        return next(now);
      }
      participants_ = planned_;
      ++round_;
      controller_.drift(1);
      round_start_ += timing_.round_period;
      RoundReport quiet;
      quiet.round = round_;
      quiet.phase = round_ >= *station_until_ ? MissionPhase::converged : MissionPhase::keeping_station;
      quiet.outcome.converged = true;
      quiet.states = states();
      quiet.emissions_total = emissions_total_;
      quiet.lost = static_cast<int>(lost_.size());
      quiet.participants = static_cast<int>(participants_.size());
      for (int id : participants_) quiet.commands[id] = Vec2::Zero();  // everyone holds
      if (last_report_) quiet.outcome.max_estimated_error_m = last_report_->outcome.max_estimated_error_m;  // no new fix
      last_report_ = quiet;
      return {.what = Do::quiet, .report = quiet};
    }
    case Stage::done:
      return finish(phase() == MissionPhase::converged ? 0 : 1, MissionReason::done);
  }
  return wait_until(now + kPoll);
}

}  // namespace swarm::control
