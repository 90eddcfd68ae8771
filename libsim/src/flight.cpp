#include "swarm/sim/flight.hpp"

#include "swarm/control/emitter_policy.hpp"
#include "swarm/control/flight_controller.hpp"
#include "swarm/control/frames.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/sim/body.hpp"
#include "swarm/sim/sensor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace swarm::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

control::PidGains pid_gains(const scenario::PidGains& g) {
  return {g.kp(), g.ki(), g.kd(), g.integral_limit(), g.output_limit()};
}
control::ErrorWeights weights(const scenario::PidGains& g) { return {g.position_weight(), g.rate_weight(), g.offset()}; }

}  // namespace

FlightResult run_flight_mission(const scenario::Scenario& s, const MissionOverrides& overrides, std::optional<bool> correction) {
  const std::uint64_t seed = overrides.seed.value_or(s.seed());
  const control::Formation formation = control::formation_from_spec(s.formation());
  const int leader = formation.origin_id();
  const SensorModel sensing = sensor_model(s, overrides);

  control::FlightGains gains;
  gains.speed = pid_gains(s.controller().speed_pid());
  gains.speed_error = weights(s.controller().speed_pid());
  gains.heading = pid_gains(s.controller().heading_pid());
  gains.heading_error = weights(s.controller().heading_pid());
  gains.correction = correction.value_or(s.controller().correction());
  control::FlightController controller(formation, gains, sensing.model, sensing.sigma_rad);
  control::FixedSchedulePolicy schedule(formation, s.emitter_policy().max_emitters());

  // Truth: everyone at its slot (plus the scenario's initial deviations), heading along +x.
  std::map<int, Body> bodies;
  for (const auto& [id, p] : initial_positions(s, formation, seed)) {
    Body b;
    b.id = id;
    b.position = Eigen::Vector3d(p.x(), p.y(), s.kinematics().altitude_m());
    b.speed_mps = s.flight_plan().leg(0).speed_mps();
    bodies[id] = b;
  }
  const BearingSensor sensor(sensing);
  const KinematicLimits limits = kinematic_limits(s);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);

  FlightResult result;
  result.scenario = s.name();
  result.correction = gains.correction;
  result.settle_threshold_m = 0.05 * formation.spacing_m();  // 2.5 m for the 50 m cell
  const double dt = s.flight_plan().time_step_s();
  const int steps_per_round = std::max(1, static_cast<int>(std::lround(s.flight_plan().round_period_s() / dt)));

  auto truth_in_formation = [&] {
    const Body& l = bodies.at(leader);
    std::map<int, Eigen::Vector2d> out;
    for (const auto& [id, b] : bodies) out[id] = control::to_formation(b.position.head<2>(), l.position.head<2>(), l.attitude.z());
    return out;
  };

  double t = 0.0, sum_sq = 0.0;
  long samples = 0;
  int step = 0, round = 0;
  for (const scenario::Leg& leg : s.flight_plan().leg()) {
    LegReport report{t, leg.speed_mps(), leg.turn_rate_deg_s(), 0.0, std::nullopt};
    double last_above = t;
    const int leg_steps = static_cast<int>(std::lround(leg.duration_s() / dt));
    for (int k = 0; k < leg_steps; ++k, ++step) {
      Body& l = bodies.at(leader);
      if (step % steps_per_round == 0) {
        // An emission round: the schedule emits, every other drone measures its bearings.
        ++round;
        const control::RoundMeasurements m = measure_round(round, schedule.select(round, {}), bodies, sensor, rng);
        // What each follower knows of its heading relative to the leader's track: its IMU (with the
        // yaw jitter) minus the track the leader announces.
        std::map<int, double> heading_to_track;
        for (const auto& [id, b] : bodies)
          heading_to_track[id] = b.attitude.z() + sensing.attitude_jitter_rad.z() * unit(rng) - l.attitude.z();
        controller.on_round(m, heading_to_track);
        result.emissions_total += static_cast<int>(m.emitters.size());
        RoundRecord r;
        r.round = round;
        r.emitters = m.emitters;
        r.positions = truth_in_formation();
        r.score = score(formation, r.positions);
        r.emissions_total = result.emissions_total;
        result.rounds.push_back(r);
      }
      // Leader flies the plan; followers fly their commands (their IMU heading carries the yaw jitter).
      const double leader_rate = leg.turn_rate_deg_s() * kDegToRad;
      fly(l, leg.speed_mps(), leader_rate, dt, limits);
      for (auto& [id, b] : bodies) {
        if (id == leader) continue;
        control::FlightState st;
        st.own_speed_mps = b.speed_mps;
        st.own_heading_rad = b.attitude.z() + sensing.attitude_jitter_rad.z() * unit(rng);
        st.leader_speed_mps = l.speed_mps;
        st.leader_heading_rad = l.attitude.z();
        st.leader_turn_rate_rad_s = leader_rate;
        const control::FlightCommand c = controller.step(id, st, dt);
        fly(b, c.speed_mps, c.yaw_rate_rad_s, dt, limits);
      }
      t += dt;
      const FormationScore sc = score(formation, truth_in_formation());
      result.samples.push_back({t, sc.max_slot_error_m, sc.rms_slot_error_m});
      sum_sq += sc.rms_slot_error_m * sc.rms_slot_error_m;
      ++samples;
      report.peak_rms_error_m = std::max(report.peak_rms_error_m, sc.rms_slot_error_m);
      if (sc.rms_slot_error_m > result.settle_threshold_m) last_above = t;
    }
    if (last_above < t - 1e-9) report.settling_s = last_above - report.start_s;
    result.legs.push_back(report);
  }
  result.rms_error_m = samples ? std::sqrt(sum_sq / static_cast<double>(samples)) : 0.0;
  return result;
}

}  // namespace swarm::sim
