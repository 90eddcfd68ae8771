#include "swarm/sim/mission.hpp"

#include "swarm/control/adjustment.hpp"
#include "swarm/control/mission.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/positioning/crlb.hpp"
#include "swarm/sim/airframe.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace swarm::sim {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

std::map<int, Eigen::Vector2d> planar(const std::map<int, Body>& bodies) {
  std::map<int, Eigen::Vector2d> out;
  for (const auto& [id, b] : bodies) out[id] = b.position.head<2>();
  return out;
}

double final_crlb(const std::map<int, Body>& bodies, const std::vector<int>& emitters, positioning::MeasurementModel model,
                  double sigma_rad) {
  if (sigma_rad <= 0.0) return 0.0;
  std::vector<positioning::Vec2> e;
  for (int id : emitters) e.push_back(bodies.at(id).position.head<2>());
  double worst = 0.0;
  for (const auto& [id, b] : bodies) {
    if (std::find(emitters.begin(), emitters.end(), id) != emitters.end()) continue;
    const auto problem = positioning::make_problem(model, e, b.position.head<2>());
    if (const auto bound = positioning::crlb(problem, b.position.head<2>(), sigma_rad)) worst = std::max(worst, bound->rmse_m);
  }
  return worst;
}

}  // namespace

SensorModel sensor_model(const scenario::Scenario& s, const MissionOverrides& overrides) {
  SensorModel m;
  // The mission's stated noise is what the simulated sensor draws with; the disturbances are the
  // simulation's own.
  m.model = control::measurement_model(s.mission());
  m.sigma_rad = overrides.sigma_deg.value_or(s.mission().noise().bearing_sigma_deg()) * kDegToRad;
  const auto& j = s.simulation().disturbance().attitude_jitter_deg();
  m.attitude_jitter_rad = Eigen::Vector3d(j.roll(), j.pitch(), j.yaw()) * kDegToRad;
  m.snapshots = s.mission().snapshots_per_round();
  m.outlier_fraction = overrides.outlier_fraction.value_or(s.simulation().disturbance().outlier_fraction());
  m.outlier_rad = overrides.outlier_deg.value_or(s.simulation().disturbance().outlier_deg()) * kDegToRad;
  return m;
}

KinematicLimits kinematic_limits(const scenario::Mission& m) {
  return {m.kinematics().max_speed_mps(), m.kinematics().max_accel_mps2(), m.kinematics().max_turn_rate_deg_s() * kDegToRad};
}

namespace {

// Every drone not in `emitters` measures them; `noise(id)` is the generator its noise comes from.
template <class Noise>
control::RoundMeasurements measure_with(int round, std::vector<int> emitters, const std::map<int, Body>& bodies, const BearingSensor& sensor,
                                        Noise&& noise) {
  control::RoundMeasurements m;
  m.round = round;
  m.emitters = std::move(emitters);
  // In id order, as a drone process measures what it hears (SimulatedDrone::measure), so that the
  // same noise falls on the same pair.
  std::vector<int> heard = m.emitters;
  std::sort(heard.begin(), heard.end());
  std::vector<const Body*> emitting;
  for (int id : heard) emitting.push_back(&bodies.at(id));
  for (const auto& [id, body] : bodies)
    if (std::find(m.emitters.begin(), m.emitters.end(), id) == m.emitters.end()) m.receivers.push_back(sensor.measure(body, emitting, noise(id)));
  return m;
}

}  // namespace

control::RoundMeasurements measure_round(int round, std::vector<int> emitters, const std::map<int, Body>& bodies,
                                         const BearingSensor& sensor, std::mt19937_64& rng) {
  return measure_with(round, std::move(emitters), bodies, sensor, [&](int) -> std::mt19937_64& { return rng; });
}

control::RoundMeasurements measure_round(int round, std::vector<int> emitters, const std::map<int, Body>& bodies,
                                         const BearingSensor& sensor, std::map<int, std::mt19937_64>& streams) {
  return measure_with(round, std::move(emitters), bodies, sensor, [&](int id) -> std::mt19937_64& { return streams.at(id); });
}

std::map<int, Eigen::Vector2d> initial_positions(const scenario::Scenario& s, const control::Formation& f, std::uint64_t seed) {
  std::map<int, Eigen::Vector2d> out;
  for (const control::Slot& slot : f.slots()) out[slot.id] = slot.position;
  for (const auto& d : s.simulation().initial().drone()) {
    if (d.has_polar())
      out[d.id()] = Eigen::Vector2d(d.polar().rho_m() * std::cos(d.polar().theta_deg() * kDegToRad),
                                    d.polar().rho_m() * std::sin(d.polar().theta_deg() * kDegToRad));
    else
      out[d.id()] = Eigen::Vector2d(d.cartesian().x_m(), d.cartesian().y_m());
  }
  const double dev = s.simulation().initial().random_deviation_fraction() * f.spacing_m();
  if (dev > 0.0) {
    const std::vector<int> trusted = control::trusted_references(s.mission(), f);
    std::mt19937_64 rng(seed ^ 0x5eed0001ULL);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (auto& [id, p] : out) {
      if (std::find(trusted.begin(), trusted.end(), id) != trusted.end()) continue;
      // Uniform in the disc: radius ∝ √u.
      const double r = dev * std::sqrt(u(rng)), a = 2.0 * std::numbers::pi * u(rng);
      p += Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
    }
  }
  return out;
}

MissionResult run_adjustment_mission(const scenario::Scenario& s, const MissionOverrides& overrides) {
  const std::uint64_t seed = overrides.seed.value_or(s.simulation().seed());
  const control::Formation formation = control::formation_from_spec(s.mission().formation());
  control::AdjustmentConfig config = control::adjustment_config(s.mission());
  const SensorModel sensing = sensor_model(s, overrides);
  const double sigma_rad = sensing.sigma_rad;
  config.sigma_rad = sigma_rad;  // the controller knows its sensor's noise level
  if (overrides.individual) config.estimation = *overrides.individual ? control::Estimation::individual : control::Estimation::cooperative;
  if (overrides.policy) config.policy = *overrides.policy;
  if (overrides.quiet_below_m) config.quiet_below_m = *overrides.quiet_below_m;

  // The coordinator swarm-formation runs, on a virtual clock; everyone is present from the start and
  // every link is up, so no timeout ever fires. The estimator is positioning's.
  control::MissionTiming timing;
  timing.muster_settle = std::chrono::milliseconds(0);
  control::Mission mission(formation, config, overrides.max_rounds.value_or(s.mission().stop().max_rounds()), timing);
  control::SwarmEstimator estimator(formation, config);
  for (int id : formation.ids()) {
    mission.drone_joined(id);
    mission.muster_answered(id);
  }
  mission.positioning_present(true);
  mission.links_ready(true);
  mission.muster_acknowledged(true);

  // Truth: bodies at their initial positions, level, with seeded unknown headings.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
  std::map<int, Body> bodies;
  std::map<int, Eigen::Vector2d> odometry;  // what each drone flew since the start, as its airframe reports it
  std::map<int, std::mt19937_64> sensor_rng;  // each drone's own noise, as its process draws it
  for (const auto& [id, p] : initial_positions(s, formation, seed)) {
    Body b;
    b.id = id;
    b.position = Eigen::Vector3d(p.x(), p.y(), s.mission().kinematics().altitude_m());
    b.attitude.z() = heading(rng);
    bodies[id] = b;
    odometry[id] = Eigen::Vector2d::Zero();
    sensor_rng.emplace(id, sensor_stream(seed, id));
  }
  const BearingSensor sensor(sensing);
  const KinematicLimits limits = kinematic_limits(s.mission());

  MissionResult result;
  result.scenario = s.mission().name();
  result.formation = formation;
  result.policy = mission.controller().policy_name();
  result.estimation = config.estimation == control::Estimation::cooperative ? "cooperative" : "individual";
  result.snapshots_per_round = s.mission().snapshots_per_round();
  RoundRecord initial;
  initial.positions = planar(bodies);
  initial.score = score(formation, initial.positions);
  result.rounds.push_back(initial);

  std::map<int, Eigen::Vector2d> measured_at;  // the geometry of the round being measured
  // Round period `round` (from the second on) moved every untrusted drone by its drift, unobserved.
  const double drift_m = s.mission().noise().drift_m();
  const std::vector<int> references = control::trusted_references(s.mission(), formation);
  auto drift = [&](int round) {
    if (!(drift_m > 0.0) || round < 2) return;
    for (auto& [id, b] : bodies)
      if (std::find(references.begin(), references.end(), id) == references.end()) b.position.head<2>() += drift_step(drift_m, seed, id, round);
  };
  auto on_report = [&](const control::RoundReport& report) {
    for (const auto& [id, displacement] : report.commands) {
      Body& b = bodies.at(id);
      const Eigen::Vector3d from = b.position;
      b.position = move_towards(from, from + Eigen::Vector3d(displacement.x(), displacement.y(), 0.0), s.mission().kinematics().round_duration_s(), limits);
      odometry[id] += (b.position - from).head<2>();
    }
    RoundRecord r;
    r.round = report.round;
    if (!report.emitters.empty()) r.measured_at = measured_at;
    r.emitters = report.emitters;
    r.positions = planar(bodies);
    r.score = score(formation, r.positions);
    r.emissions_total = report.emissions_total;
    r.max_estimated_error_m = report.outcome.max_estimated_error_m;
    for (const auto& [code, n] : report.outcome.rejected) r.rejected += n;
    r.rejected_by_code = report.outcome.rejected;
    r.cooperative = report.outcome.cooperative;
    r.outliers = report.outcome.outliers;
    for (const control::DroneEstimate& e : report.outcome.estimates) r.fix_sigma_m[e.drone] = std::sqrt(e.covariance.trace());
    for (const control::DroneEstimate& e : report.outcome.assessed)
      if (const auto at = measured_at.find(e.drone); at != measured_at.end() && !report.emitters.empty())
        r.integrity.push_back({e.drone, (e.position - at->second).norm(), e.protection_level_m, e.integrity});
    r.reacquired = report.outcome.reacquired;
    result.rounds.push_back(r);
    result.rounds_used = report.round;
    result.emissions_total = report.emissions_total;
  };

  control::MissionTime now{};
  std::vector<int> last_emitters;
  for (bool running = true; running;) {
    const control::Mission::Action a = mission.next(now);
    switch (a.what) {
      case control::Mission::Do::wait:
        now = std::max(now + std::chrono::milliseconds(1), a.until);
        break;
      case control::Mission::Do::muster:
        break;
      case control::Mission::Do::schedule: {
        drift(a.plan.round);
        measured_at = planar(bodies);
        control::RoundMeasurements m = measure_round(a.plan.round, a.plan.emitters, bodies, sensor, sensor_rng);
        m.odometry = odometry;
        for (const control::EstimateReport& r : control::reports_for(estimator.estimate(m, a.plan.participants), a.plan.participants))
          mission.estimate(r);
        last_emitters = a.plan.emitters;
        break;
      }
      case control::Mission::Do::report:
        on_report(*a.report);
        break;
      case control::Mission::Do::quiet:
        drift(a.report->round);
        on_report(*a.report);
        break;
      case control::Mission::Do::finished:
        if (a.report && a.reason != control::MissionReason::join_timeout) on_report(*a.report);
        result.converged = a.exit_code == 0;
        running = false;
        break;
    }
  }
  result.final_crlb_max_m = final_crlb(bodies, last_emitters, config.model, sigma_rad);
  for (const auto& [id, b] : mission.controller().belief())
    if (!b.trusted) result.predicted_max_m = std::max(result.predicted_max_m, std::sqrt(b.covariance.trace()));
  return result;
}

}  // namespace swarm::sim
