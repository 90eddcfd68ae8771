#include "swarm/sim/mission.hpp"

#include "swarm/control/adjustment.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/positioning/crlb.hpp"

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
  m.model = control::measurement_model(s);
  m.sigma_rad = overrides.sigma_deg.value_or(s.noise().bearing_sigma_deg()) * kDegToRad;
  const auto& j = s.noise().attitude_jitter_deg();
  m.attitude_jitter_rad = Eigen::Vector3d(j.roll(), j.pitch(), j.yaw()) * kDegToRad;
  m.snapshots = s.snapshots_per_round();
  return m;
}

KinematicLimits kinematic_limits(const scenario::Scenario& s) {
  return {s.kinematics().max_speed_mps(), s.kinematics().max_accel_mps2(), s.kinematics().max_turn_rate_deg_s() * kDegToRad};
}

control::RoundMeasurements measure_round(int round, std::vector<int> emitters, const std::map<int, Body>& bodies,
                                         const BearingSensor& sensor, std::mt19937_64& rng) {
  control::RoundMeasurements m;
  m.round = round;
  m.emitters = std::move(emitters);
  std::vector<const Body*> emitting;
  for (int id : m.emitters) emitting.push_back(&bodies.at(id));
  for (const auto& [id, body] : bodies)
    if (std::find(m.emitters.begin(), m.emitters.end(), id) == m.emitters.end()) m.receivers.push_back(sensor.measure(body, emitting, rng));
  return m;
}

std::map<int, Eigen::Vector2d> initial_positions(const scenario::Scenario& s, const control::Formation& f, std::uint64_t seed) {
  std::map<int, Eigen::Vector2d> out;
  for (const control::Slot& slot : f.slots()) out[slot.id] = slot.position;
  for (const auto& d : s.initial().drone()) {
    if (d.has_polar())
      out[d.id()] = Eigen::Vector2d(d.polar().rho_m() * std::cos(d.polar().theta_deg() * kDegToRad),
                                    d.polar().rho_m() * std::sin(d.polar().theta_deg() * kDegToRad));
    else
      out[d.id()] = Eigen::Vector2d(d.cartesian().x_m(), d.cartesian().y_m());
  }
  const double dev = s.initial().random_deviation_fraction() * f.spacing_m();
  if (dev > 0.0) {
    std::vector<int> trusted(s.trusted_reference().begin(), s.trusted_reference().end());
    if (trusted.empty()) trusted = {f.origin_id(), f.axis_id()};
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
  const std::uint64_t seed = overrides.seed.value_or(s.seed());
  const control::Formation formation = control::formation_from_spec(s.formation());
  control::AdjustmentConfig config = control::adjustment_config(s);
  const SensorModel sensing = sensor_model(s, overrides);
  const double sigma_rad = sensing.sigma_rad;
  config.sigma_rad = sigma_rad;  // the controller knows its sensor's noise level
  if (overrides.individual) config.estimation = *overrides.individual ? control::Estimation::individual : control::Estimation::cooperative;
  if (overrides.fixed_schedule)
    config.policy = *overrides.fixed_schedule ? control::PolicyKind::fixed_schedule : control::PolicyKind::crlb_greedy;
  control::AdjustmentController controller(formation, config);

  // Truth: bodies at their initial positions, level, with seeded unknown headings.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
  std::map<int, Body> bodies;
  for (const auto& [id, p] : initial_positions(s, formation, seed)) {
    Body b;
    b.id = id;
    b.position = Eigen::Vector3d(p.x(), p.y(), s.kinematics().altitude_m());
    b.attitude.z() = heading(rng);
    bodies[id] = b;
  }
  const BearingSensor sensor(sensing);
  const KinematicLimits limits = kinematic_limits(s);

  MissionResult result;
  result.scenario = s.name();
  result.formation = formation;
  result.policy = controller.policy_name();
  result.estimation = config.estimation == control::Estimation::cooperative ? "cooperative" : "individual";
  result.snapshots_per_round = s.snapshots_per_round();
  RoundRecord initial;
  initial.positions = planar(bodies);
  initial.score = score(formation, initial.positions);
  result.rounds.push_back(initial);

  std::vector<int> last_emitters;
  for (int round = 1; round <= s.stop().max_rounds(); ++round) {
    const control::RoundMeasurements m = measure_round(round, controller.schedule(round), bodies, sensor, rng);

    const control::RoundOutcome outcome = controller.update(m);
    for (const control::MotionCommand& c : outcome.commands) {
      Body& b = bodies.at(c.drone);
      const Eigen::Vector3d target = b.position + Eigen::Vector3d(c.displacement.x(), c.displacement.y(), 0.0);
      b.position = move_towards(b.position, target, s.kinematics().round_duration_s(), limits);
    }
    result.emissions_total += static_cast<int>(m.emitters.size());
    RoundRecord r;
    r.round = round;
    r.emitters = m.emitters;
    r.positions = planar(bodies);
    r.score = score(formation, r.positions);
    r.emissions_total = result.emissions_total;
    r.max_estimated_error_m = outcome.max_estimated_error_m;
    for (const auto& [code, n] : outcome.rejected) r.rejected += n;
    r.rejected_by_code = outcome.rejected;
    r.cooperative = outcome.cooperative;
    result.rounds.push_back(r);
    result.rounds_used = round;
    last_emitters = m.emitters;
    if (outcome.converged) {
      result.converged = true;
      break;
    }
  }
  result.final_crlb_max_m = final_crlb(bodies, last_emitters, config.model, sigma_rad);
  return result;
}

}  // namespace swarm::sim
