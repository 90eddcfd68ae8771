#include "flight_service.hpp"

#include "flush.hpp"

#include "swarm/control/scenario_config.hpp"
#include "swarm/dds/convert.hpp"
#include "swarm/dds/service_main.hpp"
#include "swarm/positioning/percentile.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace swarm::formation_service {
namespace {

double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

}  // namespace

FlightService::FlightService(const scenario::Mission& mission, FlightOptions options)
    : mission_(control::formation_from_spec(mission.formation()), control::flight_gains(mission), mission.flight_plan(), mission.emitter_policy().name(),
               control::policy_config(control::adjustment_config(mission))),
      coordinator_(mission_, options.timing),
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
        if (e.round() == 0) coordinator_.muster_answered(e.drone());
        else coordinator_.estimate(dds::to_report(e, mission_.formation()));  // a stale one, or one not asked for, is dropped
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
    loop_.post([this, round, track] { coordinator_.leader_track(round, track); });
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
      coordinator_.imu(m.drone(), static_cast<int>(m.step()), {m.speed_mps(), m.heading_rad()});  // a stale one is dropped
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
    coordinator_.positioning_present(joined);
    return;
  }
  const std::vector<int> ids = dds::drone_ids(e.user_data);
  if (ids.empty()) return;
  if (joined) {
    drones_by_peer_[e.guid] = ids;
    for (int id : ids) {
      const bool was_lost = coordinator_.lost().count(id) > 0;
      if (coordinator_.drone_joined(id) && was_lost && coordinator_.flying())
        spdlog::info("event=drone_back drone={} round={} step={}", id, coordinator_.round(), coordinator_.step());
    }
    return;
  }
  for (int id : drones_lost_with(drones_by_peer_, e.guid))
    if (coordinator_.drone_lost(id)) spdlog::warn("event=drone_lost drone={} round={}", id, coordinator_.round());
}

void FlightService::publish_schedule(int step, const control::RoundPlan& plan) {
  msg::EmitterSchedule sc;
  sc.round(static_cast<std::uint32_t>(plan.round));
  sc.step(static_cast<std::uint32_t>(step));
  sc.emitters(std::vector<std::int32_t>(plan.emitters.begin(), plan.emitters.end()));
  for (const auto& [id, b] : plan.participants) sc.participants().push_back(dds::to_msg(id, b));
  sc.stamp_ns(dds::now_ns());
  schedules_->write(sc);
}

void FlightService::publish_status(msg::FormationPhase phase) {
  msg::FormationStatus st;
  st.round(static_cast<std::uint32_t>(coordinator_.round()));
  st.phase(phase);
  const std::vector<int>& emitters = coordinator_.emitters();
  st.emitters(std::vector<std::int32_t>(emitters.begin(), emitters.end()));
  double worst = 0.0;
  for (const auto& [id, state] : coordinator_.states()) {
    msg::DroneStatus d;
    d.drone(id);
    d.state(dds::to_msg(state));
    const auto slot = *mission_.formation().slot(id);
    const auto estimate = id == leader_ ? std::optional<positioning::Vec2>(slot) : mission_.estimate(id);
    if (estimate) {
      d.estimate(dds::to_msg(*estimate));
      d.estimated_error_m((slot - *estimate).norm());
      if (coordinator_.present().count(id)) worst = std::max(worst, d.estimated_error_m());
    }
    st.drones().push_back(d);
  }
  st.max_estimated_error_m(worst);
  st.emissions_total(static_cast<std::uint32_t>(mission_.emissions_total()));
  st.stamp_ns(dds::now_ns());
  status_->write(st);
}

void FlightService::publish_commands(int step, const std::vector<control::VelocityCommand>& commands) {
  // Followers fly their velocity commands; the leader's command is the tick of its own plan.
  const auto round = static_cast<std::uint32_t>(coordinator_.round());
  auto base = [&](int drone, msg::CommandKind kind) {
    msg::MotionCommand m;
    m.drone(drone);
    m.round(round);
    m.kind(kind);
    m.step(static_cast<std::uint32_t>(step));
    return m;
  };
  // One sample for the step, an entry per drone.
  msg::MotionCommands batch;
  batch.round(round);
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

void FlightService::log_completed(Clock::time_point t0) const {
  using positioning::percentile;
  spdlog::info("event=completed steps={} rounds={} emissions={} lost={} back={} late_steps={} control_ms_p50={:.3f} control_ms_p99={:.3f} "
               "step_ms_p50={:.3f} step_ms_p99={:.3f} wall_s={:.2f}",
               mission_.steps(), coordinator_.round(), mission_.emissions_total(), fmt::join(coordinator_.lost(), ","),
               fmt::join(coordinator_.back(), ","), coordinator_.late_steps(), percentile(times_.estimate_to_command_ms, 0.5),
               percentile(times_.estimate_to_command_ms, 0.99), percentile(times_.step_ms, 0.5), percentile(times_.step_ms, 0.99),
               std::chrono::duration<double>(Clock::now() - t0).count());
}

int FlightService::run() {
  spdlog::info("event=start domain={} formation=\"{}\" flying=true steps={} time_scale={}", options_.domain, mission_.formation().describe(),
               mission_.steps(), options_.timing.time_scale);
  publish_status(msg::PHASE_WAITING_FOR_DRONES);
  using Do = control::FlightCoordinator::Do;
  Clock::time_point t0 = Clock::now();
  while (!loop_.stopped()) {
    // What the coordinator cannot hear of by events, and needs only until it flies: the transport's
    // matches and the muster's acknowledgement.
    if (coordinator_.starting()) {
      const auto peers = static_cast<int>(drones_by_peer_.size());
      coordinator_.links_ready(commands_->matched() >= peers && schedules_->matched() >= peers + 1);
      coordinator_.muster_acknowledged(schedules_->wait_acknowledged(std::chrono::milliseconds(0)));
    }
    const control::FlightCoordinator::Action a = coordinator_.next(Clock::now());
    switch (a.what) {
      case Do::wait:
        if (!loop_.run_until(std::min(a.until, Clock::now() + std::chrono::milliseconds(20)), [this] { return coordinator_.changed(); })) return 3;
        break;
      case Do::muster: {
        for (int id : coordinator_.absent_at_start()) spdlog::warn("event=absent_at_start drone={} detail=\"flying without it\"", id);
        msg::EmitterSchedule muster;
        muster.stamp_ns(dds::now_ns());
        schedules_->write(muster);
        break;
      }
      case Do::schedule:
        if (a.step == 0) {
          if (a.muster_timeout) spdlog::warn("event=muster_timeout unheard={} detail=\"starting anyway\"", fmt::join(a.unheard, ","));
          t0 = Clock::now();
        }
        if (!a.imu_late.empty()) spdlog::warn("event=imu_late step={} drones={}", a.step, fmt::join(a.imu_late, ","));
        publish_schedule(a.step, a.plan);
        break;
      case Do::command: {
        if (!a.round) {
          if (!a.imu_late.empty()) spdlog::warn("event=imu_late step={} drones={}", a.step, fmt::join(a.imu_late, ","));
          publish_commands(a.step, a.commands);
          times_.step_ms.push_back(ms_between(a.states_at, Clock::now()));
          break;
        }
        const control::FlightRound& r = *a.round;
        if (r.late) spdlog::warn("event=round_late round={} track={} estimates={}/{}", r.round, r.track, r.estimates, r.participants);
        publish_commands(a.step, a.commands);
        times_.estimate_to_command_ms.push_back(ms_between(r.complete_at, Clock::now()));
        times_.step_ms.push_back(ms_between(a.states_at, Clock::now()));
        publish_status(msg::PHASE_FLYING);
        spdlog::info("event=round round={} step={} emitters={} estimates={}/{} fixes={} latency_ms={:.3f} control_ms={:.3f}", r.round, r.step,
                     fmt::join(r.emitters, ","), r.estimates, r.participants, r.fixes, ms_between(r.scheduled_at, r.complete_at),
                     times_.estimate_to_command_ms.back());
        break;
      }
      case Do::finished:
        switch (a.reason) {
          case control::FlightReason::start_failed:
            spdlog::error("event=start_failed positioning={} drones_present={}", coordinator_.has_positioning(), coordinator_.present().size());
            return 1;
          case control::FlightReason::leader_lost:
            spdlog::error("event=failed step={} reason=leader_lost", a.step);
            publish_status(msg::PHASE_FAILED);
            return 1;
          default:
            publish_status(msg::PHASE_COMPLETED);
            log_completed(t0);
            return a.exit_code;
        }
    }
  }
  return 3;
}

}  // namespace swarm::formation_service
