#include "flight_service.hpp"

#include "flush.hpp"

#include "swarm/control/scenario_config.hpp"
#include "swarm/dds/convert.hpp"
#include "swarm/dds/service_main.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <memory>
#include <cmath>
#include <stdexcept>

namespace swarm::formation_service {
namespace {

using Clock = dds::EventLoop::Clock;

double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

FlightService::FlightService(const scenario::Scenario& s, FlightOptions options)
    : mission_(control::formation_from_spec(s.formation()), control::flight_gains(s), s.flight_plan(), s.emitter_policy().name(),
               control::policy_config(control::adjustment_config(s))),
      options_(options),
      leader_(mission_.formation().origin_id()) {
  dds::ParticipantOptions po;
  po.domain = options_.domain;
  po.name = "swarm-formation";
  po.user_data = "swarm-formation";
  po.identity = "formation";
  po.type_information = options_.type_information;
  participant_ = std::make_unique<dds::Participant>(po, [this](const dds::PeerEvent& e) { loop_.post([this, e] { on_peer(e); }); });
  schedules_.emplace(participant_->writer(dds::kEmitterSchedule));
  commands_.emplace(participant_->writer(dds::kMotionCommands));
  status_.emplace(participant_->writer(dds::kFormationStatus));
  participant_->reader(dds::kPositionEstimates, [this](const msg::PositionEstimates& b, const auto&) {
    loop_.post([this, b = std::make_shared<const msg::PositionEstimates>(b)] {
      for (const auto& e : b->estimates()) {
        if (e.round() == 0) {
          heard_.insert(e.drone());
          continue;
        }
        if (static_cast<int>(e.round()) != round_ || !participants_.count(e.drone())) continue;  // stale, or not asked for
        estimates_[e.drone()] = dds::to_report(e, mission_.formation());
      }
    });
  });
  participant_->reader(dds::kEmitterAnnouncement, [this](const msg::EmitterAnnouncement& a, const auto& meta) {
    if (!a.leads()) return;
    if (!participant_->speaks_for(meta.publication_handle, leader_)) {
      spdlog::warn("event=rejected reason=impersonation emitter={} round={} detail=\"a track whose writer's credentials are not the leader's\"",
                   a.emitter(), a.round());
      return;
    }
    const auto& t = a.track();
    // Only the leader's, and only a track that can be flown: finite, non-negative rates of change.
    const bool finite = std::isfinite(t.speed_mps()) && std::isfinite(t.commanded_speed_mps()) && std::isfinite(t.accel_mps2()) &&
                        std::isfinite(t.heading_rad()) && std::isfinite(t.turn_rate_rad_s()) && std::isfinite(t.commanded_turn_rate_rad_s()) &&
                        std::isfinite(t.turn_accel_rad_s2());
    if ((a.emitter() != leader_ && a.emitter() != -1) || !finite || t.accel_mps2() < 0 || t.turn_accel_rad_s2() < 0 || t.step() > 100000000u) {
      spdlog::warn("event=track_rejected round={} emitter={} detail=\"not the leader's, or not finite\"", a.round(), a.emitter());
      return;
    }
    const control::LeaderTrack track{static_cast<int>(t.step()), t.speed_mps(), t.commanded_speed_mps(), t.accel_mps2(), t.heading_rad(),
                                     t.turn_rate_rad_s(), t.commanded_turn_rate_rad_s(), t.turn_accel_rad_s2()};
    const int round = static_cast<int>(a.round());
    loop_.post([this, round, track] {
      // It must describe the step its round was scheduled at (a stale or future one is dropped).
      if (round != round_ || track.step != (round - 1) * mission_.steps_per_round()) return;
      tracks_[round] = track;
    });
  });
  participant_->reader(dds::kImuState, [this](const msg::ImuState& m, const auto& meta) {
    if (!participant_->speaks_for(meta.publication_handle, m.drone())) {
      spdlog::warn("event=rejected reason=impersonation drone={} step={} detail=\"an IMU state whose writer's credentials are not drone {}'s\"",
                   m.drone(), m.step(), m.drone());
      return;
    }
    loop_.post([this, m] {
      // A state for a step not yet due, or not finite, cannot be used: dropped and logged.
      if (!mission_.formation().slot(m.drone()) || m.step() > static_cast<std::uint32_t>(mission_.steps()) ||
          !std::isfinite(m.speed_mps()) || !std::isfinite(m.heading_rad()) || m.speed_mps() < 0) {
        spdlog::warn("event=imu_rejected drone={} step={} speed={} heading={}", m.drone(), m.step(), m.speed_mps(), m.heading_rad());
        return;
      }
      const int step = static_cast<int>(m.step());
      if (step < step_) return;  // stale
      imu_[step][m.drone()] = {m.speed_mps(), m.heading_rad()};
    });
  });
}

FlightService::~FlightService() {
  const bool delivered = flush_last_samples(*status_, *commands_, *schedules_);
  if (!delivered) spdlog::warn("event=flush_timeout detail=\"some reader did not acknowledge the last samples\"");
  schedules_.reset();
  commands_.reset();
  status_.reset();
  participant_.reset();
}

void FlightService::on_peer(const dds::PeerEvent& e) {
  const bool joined = e.kind == dds::PeerEvent::joined;
  if (e.user_data == "swarm-positioning") {
    positioning_ = joined;
    return;
  }
  const std::vector<int> ids = dds::drone_ids(e.user_data);
  if (ids.empty()) return;
  if (joined) {
    drones_by_peer_[e.guid] = ids;
    for (int id : ids) {
      if (!mission_.formation().slot(id) || present_.count(id)) continue;
      present_.insert(id);
      if (!lost_.erase(id)) continue;
      // Its link is back (or, absent at the start, it came late): taken back into the loop.
      mission_.drone_joined(id);
      if (!flying_) continue;
      back_.insert(id);
      spdlog::info("event=drone_back drone={} round={} step={}", id, round_, step_);
    }
    return;
  }
  for (int id : drones_lost_with(drones_by_peer_, e.guid)) {
    if (present_.erase(id)) {
      lost_.insert(id);
      mission_.drone_lost(id);
      spdlog::warn("event=drone_lost drone={} round={}", id, round_);
    }
  }
}

bool FlightService::awaited(int id) const { return mission_.present().count(id) && !mission_.catching_up(id); }

bool FlightService::states_in(int step) {
  const auto& in = imu_[step];
  return std::all_of(present_.begin(), present_.end(), [&](int id) { return !awaited(id) || in.count(id) > 0; });
}

bool FlightService::wait(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  while (!done()) {
    if (Clock::now() >= until) return false;
    if (!loop_.run_until(std::min(until, Clock::now() + std::chrono::milliseconds(20)), done)) return false;
  }
  return true;
}

bool FlightService::start() {
  const auto all = mission_.formation().ids().size();
  const auto deadline = Clock::now() + options_.start_timeout;
  auto ready = [&] {
    const auto peers = static_cast<int>(drones_by_peer_.size());
    const bool matched = commands_->matched() >= peers && schedules_->matched() >= peers + 1;
    return positioning_ && matched && (present_.size() == all || (Clock::now() >= deadline && present_.count(leader_)));
  };
  publish_status(0, msg::PHASE_WAITING_FOR_DRONES, {});
  if (!wait(ready, options_.start_timeout * 2)) {
    spdlog::error("event=start_failed positioning={} drones_present={}", positioning_, present_.size());
    return false;
  }
  for (int id : mission_.formation().ids())
    if (!present_.count(id)) {
      // Flown without from the start; a drone that appears later is taken in as a lost one back.
      lost_.insert(id);
      mission_.drone_lost(id);
      spdlog::warn("event=absent_at_start drone={} detail=\"flying without it\"", id);
    }
  flying_ = true;
  // The muster (see swarm.idl), as the adjusting mission has it.
  msg::EmitterSchedule muster;
  muster.stamp_ns(dds::now_ns());
  schedules_->write(muster);
  const bool mustered = wait(
      [&] {
        return schedules_->wait_acknowledged(std::chrono::milliseconds(0)) && std::includes(heard_.begin(), heard_.end(), present_.begin(), present_.end());
      },
      std::chrono::milliseconds(3000));
  if (!mustered) spdlog::warn("event=muster_timeout detail=\"starting anyway\"");
  loop_.run_until(Clock::now() + std::chrono::milliseconds(100));
  return !loop_.stopped();
}

void FlightService::publish_status(int round, msg::FormationPhase phase, const std::vector<int>& emitters) {
  msg::FormationStatus st;
  st.round(static_cast<std::uint32_t>(round));
  st.phase(phase);
  st.emitters(std::vector<std::int32_t>(emitters.begin(), emitters.end()));
  double worst = 0.0;
  for (int id : mission_.formation().ids()) {
    msg::DroneStatus d;
    d.drone(id);
    d.state(lost_.count(id) ? msg::DRONE_LOST : present_.count(id) ? msg::DRONE_OK : msg::DRONE_ABSENT);
    const auto slot = *mission_.formation().slot(id);
    const auto estimate = id == leader_ ? std::optional<positioning::Vec2>(slot) : mission_.estimate(id);
    if (estimate) {
      d.estimate(dds::to_msg(*estimate));
      d.estimated_error_m((slot - *estimate).norm());
      if (present_.count(id)) worst = std::max(worst, d.estimated_error_m());
    } else if (present_.count(id) && round > 0) {
      d.state(msg::DRONE_UNLOCATED);
    }
    if (mission_.catching_up(id)) d.state(msg::DRONE_UNLOCATED);  // back, not yet on the mission clock
    st.drones().push_back(d);
  }
  st.max_estimated_error_m(worst);
  st.emissions_total(static_cast<std::uint32_t>(mission_.emissions_total()));
  st.stamp_ns(dds::now_ns());
  status_->write(st);
}

void FlightService::publish_commands(int step, const std::vector<control::VelocityCommand>& commands) {
  // Followers fly their velocity commands; the leader's command is the tick of its own plan.
  auto base = [&](int drone, msg::CommandKind kind) {
    msg::MotionCommand m;
    m.drone(drone);
    m.round(static_cast<std::uint32_t>(round_));
    m.kind(kind);
    m.step(static_cast<std::uint32_t>(step));
    return m;
  };
  // One sample for the step, an entry per drone.
  msg::MotionCommands batch;
  batch.round(static_cast<std::uint32_t>(round_));
  batch.step(static_cast<std::uint32_t>(step));
  for (const auto& c : commands) {
    msg::MotionCommand m = base(c.drone, msg::COMMAND_VELOCITY);
    m.speed_mps(c.speed_mps);
    m.yaw_rate_rad_s(c.yaw_rate_rad_s);
    batch.commands().push_back(m);
  }
  batch.commands().push_back(base(leader_, msg::COMMAND_FLIGHT_PLAN));
  batch.stamp_ns(dds::now_ns());
  for (auto& c : batch.commands()) c.stamp_ns(batch.stamp_ns());
  commands_->write(batch);
}

int FlightService::run() {
  spdlog::info("event=start domain={} formation=\"{}\" flying=true steps={} time_scale={}", options_.domain, mission_.formation().describe(),
               mission_.steps(), options_.time_scale);
  if (!start()) return loop_.stopped() ? 3 : 1;
  const auto t0 = Clock::now();
  const auto step_wall = std::chrono::duration<double>(mission_.dt_s() / options_.time_scale);
  std::vector<int> emitters;
  for (int k = 0; k < mission_.steps(); ++k) {
    step_ = k;
    if (!present_.count(leader_)) {
      spdlog::error("event=failed step={} reason=leader_lost", k);
      publish_status(round_, msg::PHASE_FAILED, emitters);
      return 1;
    }
    // The mission clock: step k starts no earlier than k steps of scaled time after the start.
    const auto due = t0 + std::chrono::duration_cast<Clock::duration>(step_wall * k);
    if (!loop_.run_until(due)) return 3;
    // Every present drone's state at the start of step k.
    if (!wait([&] { return states_in(k); }, options_.step_timeout)) {
      if (loop_.stopped()) return 3;
      ++late_steps_;
      std::vector<int> late;
      for (int id : present_)
        if (awaited(id) && !imu_[k].count(id)) late.push_back(id);
      spdlog::warn("event=imu_late step={} drones={}", k, fmt::join(late, ","));
    }
    const auto states_at = Clock::now();
    for (const auto& [id, s] : imu_[k])
      if (id != leader_) mission_.imu(id, k, s);
    if (mission_.emission_step(k)) {
      const control::RoundPlan plan = mission_.plan(k);
      round_ = plan.round;
      emitters = plan.emitters;
      participants_.clear();
      estimates_.clear();
      for (const auto& [id, b] : plan.participants) participants_.insert(id);
      msg::EmitterSchedule sc;
      sc.round(static_cast<std::uint32_t>(plan.round));
      sc.step(static_cast<std::uint32_t>(k));
      sc.emitters(std::vector<std::int32_t>(plan.emitters.begin(), plan.emitters.end()));
      for (const auto& [id, b] : plan.participants) sc.participants().push_back(dds::to_msg(id, b));
      sc.stamp_ns(dds::now_ns());
      schedules_->write(sc);
      const auto scheduled_at = Clock::now();
      // The leader's track and one estimate per participant (or the timeout).
      auto round_in = [&] { return tracks_.count(round_) && estimates_.size() >= participants_.size(); };
      if (!wait(round_in, options_.round_timeout)) {
        if (loop_.stopped()) return 3;
        spdlog::warn("event=round_late round={} track={} estimates={}/{}", round_, tracks_.count(round_) > 0, estimates_.size(), participants_.size());
      }
      const auto estimates_at = Clock::now();
      const double round_ms = ms_between(scheduled_at, estimates_at);
      if (const auto t = tracks_.find(round_); t != tracks_.end()) mission_.leader_track(t->second);
      std::vector<control::EstimateReport> reports;
      for (const auto& [id, r] : estimates_) reports.push_back(r);
      const int fixes = mission_.estimates(round_, reports);
      tracks_.erase(tracks_.begin(), tracks_.lower_bound(round_ - 2));
      publish_commands(k, mission_.step(k));
      times_.estimate_to_command_ms.push_back(ms_between(estimates_at, Clock::now()));
      times_.step_ms.push_back(ms_between(states_at, Clock::now()));
      publish_status(round_, msg::PHASE_FLYING, emitters);
      spdlog::info("event=round round={} step={} emitters={} estimates={}/{} fixes={} latency_ms={:.3f} control_ms={:.3f}", round_, k,
                   fmt::join(emitters, ","), estimates_.size(), participants_.size(), fixes, round_ms, times_.estimate_to_command_ms.back());
    } else {
      publish_commands(k, mission_.step(k));
      times_.step_ms.push_back(ms_between(states_at, Clock::now()));
    }
    imu_.erase(imu_.begin(), imu_.lower_bound(k));
  }
  // The last step flown by everyone (their final poses are then out for scoring).
  const int end = mission_.steps();
  wait([&] { return states_in(end); }, options_.step_timeout);
  publish_status(round_, msg::PHASE_COMPLETED, emitters);
  auto pct = [](std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(std::floor(p * static_cast<double>(v.size() - 1)))];
  };
  spdlog::info("event=completed steps={} rounds={} emissions={} lost={} back={} late_steps={} control_ms_p50={:.3f} control_ms_p99={:.3f} "
               "step_ms_p50={:.3f} step_ms_p99={:.3f} wall_s={:.2f}",
               end, round_, mission_.emissions_total(), fmt::join(lost_, ","), fmt::join(back_, ","), late_steps_, pct(times_.estimate_to_command_ms, 0.5),
               pct(times_.estimate_to_command_ms, 0.99), pct(times_.step_ms, 0.5), pct(times_.step_ms, 0.99),
               std::chrono::duration<double>(Clock::now() - t0).count());
  return 0;
}

}  // namespace swarm::formation_service
