#include "swarm/sim/flight.hpp"

#include "swarm/control/estimator.hpp"
#include "swarm/control/flight_coordinator.hpp"
#include "swarm/control/frames.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/sim/airframe.hpp"
#include "swarm/sim/body.hpp"
#include "swarm/sim/sensor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace swarm::sim {

FlightScorer::FlightScorer(control::Formation formation, const scenario::FlightPlan& plan)
    : formation_(std::move(formation)),
      legs_(control::leg_spans(plan)),
      dt_(plan.time_step_s()),
      threshold_m_(0.05 * formation_.spacing_m()) {}  // 2.5 m for the 50 m cell

void FlightScorer::add(int step, const std::map<int, Eigen::Vector3d>& positions, double leader_yaw_rad) {
  const auto leader = positions.find(formation_.origin_id());
  if (leader == positions.end()) return;
  std::map<int, Eigen::Vector2d> in_formation;
  for (const auto& [id, p] : positions)
    in_formation[id] = control::to_formation(p.head<2>(), leader->second.head<2>(), leader_yaw_rad);
  const FormationScore sc = score(formation_, in_formation);
  samples_.push_back({(step + 1) * dt_, sc.max_slot_error_m, sc.rms_slot_error_m});
  for (const auto& [id, p] : positions) tracks_[id].push_back(p.head<2>());
  steps_.push_back(step);
}

void FlightScorer::finish(FlightResult& out) const {
  out.samples = samples_;
  out.tracks = tracks_;
  out.settle_threshold_m = threshold_m_;
  out.legs.clear();
  double sum_sq = 0.0;
  for (const FlightSample& s : samples_) sum_sq += s.rms_slot_error_m * s.rms_slot_error_m;
  out.rms_error_m = samples_.empty() ? 0.0 : std::sqrt(sum_sq / static_cast<double>(samples_.size()));
  for (const control::LegSpan& leg : legs_) {
    LegReport r{leg.first_step * dt_, leg.speed_mps, leg.turn_rate_rad_s * 180.0 / std::numbers::pi, 0.0, std::nullopt};
    const double end = (leg.first_step + leg.steps) * dt_;
    double last_above = r.start_s;
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      if (steps_[k] < leg.first_step || steps_[k] >= leg.first_step + leg.steps) continue;
      r.peak_rms_error_m = std::max(r.peak_rms_error_m, samples_[k].rms_slot_error_m);
      if (samples_[k].rms_slot_error_m > threshold_m_) last_above = samples_[k].t_s;
    }
    if (last_above < end - 1e-9) r.settling_s = last_above - r.start_s;
    out.legs.push_back(r);
  }
}

FlightResult run_flight_mission(const scenario::Scenario& s, const MissionOverrides& overrides, std::optional<bool> correction) {
  const std::uint64_t seed = overrides.seed.value_or(s.simulation().seed());
  const control::Formation formation = control::formation_from_spec(s.mission().formation());
  const int leader = formation.origin_id();
  const SensorModel sensing = sensor_model(s, overrides);
  control::FlightGains gains = control::flight_gains(s.mission());
  if (correction) gains.correction = *correction;

  // The control loop swarm-formation runs, and positioning's estimator.
  control::AdjustmentConfig estimation = control::adjustment_config(s.mission());
  estimation.sigma_rad = sensing.sigma_rad;
  const std::string policy = overrides.policy.value_or(s.mission().emitter_policy().name());
  control::FlightMission mission(formation, gains, s.mission().flight_plan(), policy, control::policy_config(estimation));
  control::SwarmEstimator estimator(formation, estimation);

  // Truth: everyone at its slot (plus the scenario's initial deviations), heading along +x at the
  // first leg's speed. Each drone has its own sensor and IMU noise streams, as its own process has.
  std::map<int, Body> bodies;
  std::map<int, std::mt19937_64> sensor_rng, imu_rng;
  for (const auto& [id, p] : initial_positions(s, formation, seed)) {
    Body b;
    b.id = id;
    b.position = Eigen::Vector3d(p.x(), p.y(), s.mission().kinematics().altitude_m());
    b.speed_mps = s.mission().flight_plan().leg(0).speed_mps();
    bodies[id] = b;
    sensor_rng.emplace(id, sensor_stream(seed, id));
    imu_rng.emplace(id, imu_stream(seed, id));
  }
  const BearingSensor sensor(sensing);
  const KinematicLimits limits = kinematic_limits(s.mission());
  const double yaw_jitter = sensing.attitude_jitter_rad.z();
  const LeaderLimits leading = leader_limits(s.mission());

  FlightResult result;
  result.scenario = s.mission().name();
  result.correction = gains.correction;
  FlightScorer scorer(formation, s.mission().flight_plan());

  auto truth_in_formation = [&] {
    const Body& l = bodies.at(leader);
    std::map<int, Eigen::Vector2d> out;
    for (const auto& [id, b] : bodies) out[id] = control::to_formation(b.position.head<2>(), l.position.head<2>(), l.attitude.z());
    return out;
  };

  // The coordinator swarm-formation runs, on a virtual clock and unpaced: everyone is present from
  // the start, every link is up and every state, track and estimate is in before it is waited for,
  // so no timeout ever fires.
  control::MissionTiming timing;
  timing.muster_settle = std::chrono::milliseconds(0);
  timing.time_scale = 0.0;
  control::FlightCoordinator coordinator(mission, timing);
  for (int id : formation.ids()) {
    coordinator.drone_joined(id);
    coordinator.muster_answered(id);
  }
  coordinator.positioning_present(true);
  coordinator.links_ready(true);
  coordinator.muster_acknowledged(true);
  // Every drone reads its IMU at the start of a step (after flying the one before), as its agent
  // reports it; the leader's goes into its announcement.
  std::map<int, control::ImuState> imu;
  auto read_imus = [&](int step) {
    for (auto& [id, b] : bodies) {
      imu[id] = read_imu(b, yaw_jitter, imu_rng.at(id));
      coordinator.imu(id, step, imu[id]);
    }
  };
  read_imus(0);

  control::MissionTime now{};
  for (bool running = true; running;) {
    const control::FlightCoordinator::Action a = coordinator.next(now);
    switch (a.what) {
      case control::FlightCoordinator::Do::wait:
        now = std::max(now + std::chrono::milliseconds(1), a.until);
        break;
      case control::FlightCoordinator::Do::muster:
        break;
      case control::FlightCoordinator::Do::schedule: {
        // An emission round: the leader announces its track with its emission; the scheduled drones
        // emit, every other drone measures its bearings with its own sensor.
        const control::RoundPlan& plan = a.plan;
        coordinator.leader_track(plan.round, leader_track(a.step, bodies.at(leader), imu.at(leader), leg_at(mission.legs(), a.step), leading));
        control::RoundMeasurements m;
        m.round = plan.round;
        m.emitters = plan.emitters;
        // Each receiver measures the emitters in the order of their numbers (as swarm-drone's simulated
        // sensor does, so both draw the same noise for the same emitter).
        std::vector<int> by_number = plan.emitters;
        std::sort(by_number.begin(), by_number.end());
        std::vector<const Body*> emitting;
        for (int id : by_number) emitting.push_back(&bodies.at(id));
        for (auto& [id, body] : bodies)
          if (std::find(plan.emitters.begin(), plan.emitters.end(), id) == plan.emitters.end())
            m.receivers.push_back(sensor.measure(body, emitting, sensor_rng.at(id)));
        for (const control::EstimateReport& r : control::reports_for(estimator.estimate(m, plan.participants), plan.participants))
          coordinator.estimate(r);
        break;
      }
      case control::FlightCoordinator::Do::command: {
        if (a.round) {
          RoundRecord r;
          r.round = a.round->round;
          r.emitters = a.round->emitters;
          r.positions = truth_in_formation();
          r.score = score(formation, r.positions);
          r.emissions_total = mission.emissions_total();
          result.rounds.push_back(r);
        }
        // The leader flies its plan; followers fly their commands.
        fly_leader(bodies.at(leader), leg_at(mission.legs(), a.step), mission.dt_s(), limits, leading);
        for (const control::VelocityCommand& c : a.commands) fly(bodies.at(c.drone), c.speed_mps, c.yaw_rate_rad_s, mission.dt_s(), limits);
        std::map<int, Eigen::Vector3d> positions;
        for (const auto& [id, b] : bodies) positions[id] = b.position;
        scorer.add(a.step, positions, bodies.at(leader).attitude.z());
        read_imus(a.step + 1);
        break;
      }
      case control::FlightCoordinator::Do::finished:
        running = false;
        break;
    }
  }
  scorer.finish(result);
  result.emissions_total = mission.emissions_total();
  return result;
}

}  // namespace swarm::sim
