#include "swarm/control/scenario_config.hpp"

#include "swarm/control/flight_defaults.hpp"

#include <numbers>

namespace swarm::control {

std::optional<scenario::LoadError> check_mission(const scenario::Mission& m, const std::string& file) {
  const std::string& name = m.emitter_policy().name();
  const PolicyRegistration* policy = find_emitter_policy(name);
  if (!policy)
    return scenario::LoadError{file, 0, 0, "mission.emitter_policy.name",
                               "no emitter policy named \"" + name + "\" (registered: " + emitter_policy_names() + ")"};
  if (m.has_flight_plan() && !policy->flies)
    return scenario::LoadError{file, 0, 0, "mission.emitter_policy.name", "the emitter policy \"" + name + "\" cannot plan a flying mission's rounds"};
  return std::nullopt;
}

std::optional<scenario::LoadError> load_checked_scenario(const std::string& path, scenario::Scenario& out) {
  if (auto e = scenario::load_scenario(path, out)) return e;
  return check_mission(out.mission(), path);
}

std::optional<scenario::LoadError> parse_checked_scenario(const std::string& text, const std::string& name, scenario::Scenario& out) {
  if (auto e = scenario::parse_scenario(text, name, out)) return e;
  return check_mission(out.mission(), name);
}

std::optional<scenario::LoadError> load_checked_mission(const std::string& path, scenario::Mission& out) {
  if (auto e = scenario::load_mission(path, out)) return e;
  return check_mission(out, path);
}

Formation formation_from_spec(const scenario::Formation& spec) {
  if (const scenario::ShapeRegistration* shape = scenario::shape_of(spec)) return Formation::from_layout(shape->layout(spec));
  return Formation::from_slots({});
}

positioning::MeasurementModel measurement_model(const scenario::Mission& m) {
  return m.measurement() == scenario::BEARINGS ? positioning::MeasurementModel::bearings : positioning::MeasurementModel::pair_angles;
}

AdjustmentConfig adjustment_config(const scenario::Mission& m) {
  AdjustmentConfig c;
  c.estimation = m.controller().estimation() == scenario::Controller::INDIVIDUAL ? Estimation::individual : Estimation::cooperative;
  c.policy = m.emitter_policy().name();
  c.max_emitters = m.emitter_policy().max_emitters();
  c.model = measurement_model(m);
  c.sigma_rad = m.noise().bearing_sigma_deg() * std::numbers::pi / 180.0;
  c.gain = m.controller().gain();
  c.tolerance_m = m.stop().tolerance_m();
  c.quiet_below_m = m.emitter_policy().quiet_below_m();
  c.rotate_candidates = m.emitter_policy().rotate_candidates();
  c.drift_m = m.noise().drift_m();
  c.keep_station_rounds = m.stop().keep_station_rounds();
  c.trusted.assign(m.trusted_reference().begin(), m.trusted_reference().end());
  c.integrity = integrity_params(m);
  // Flying, every follower is located alone each round: the cooperative window offsets past rounds by
  // odometry in a frame that does not move, and a flying formation's frame does.
  if (m.has_flight_plan()) c.estimation = Estimation::individual;
  return c;
}

positioning::IntegrityParams integrity_params(const scenario::Mission& m) {
  const scenario::Integrity& i = m.integrity();
  positioning::IntegrityParams p;
  p.integrity_risk = i.integrity_risk();
  p.alert_limit_m = i.alert_limit_m() > 0 ? i.alert_limit_m() : i.alert_limit_fraction() * formation_from_spec(m.formation()).spacing_m();
  p.fault_probability = i.fault_probability();
  p.false_alarm = i.false_alarm();
  return p;
}

std::vector<int> trusted_references(const scenario::Mission& m, const Formation& formation) {
  std::vector<int> trusted(m.trusted_reference().begin(), m.trusted_reference().end());
  if (trusted.empty()) trusted = {formation.origin_id(), formation.axis_id()};
  return trusted;
}

namespace {
PidGains pid_gains(const scenario::PidGains& g) { return {g.kp(), g.ki(), g.kd(), g.integral_limit(), g.output_limit()}; }
ErrorWeights weights(const scenario::PidGains& g) { return {g.position_weight(), g.rate_weight(), g.offset()}; }
}  // namespace

FlightGains flight_gains(const scenario::Mission& m) {
  const scenario::Controller c = flown_controller(m.controller());
  const scenario::PidGains& speed = c.speed_pid();
  const scenario::PidGains& heading = c.heading_pid();
  FlightGains g;
  g.speed = pid_gains(speed);
  g.speed_error = weights(speed);
  g.heading = pid_gains(heading);
  g.heading_error = weights(heading);
  g.correction = c.correction();
  g.dead_reckoning_noise_m = c.dead_reckoning_noise_m();
  g.fix_noise_floor_m = c.fix_noise_floor_m();
  g.correct_below_m = c.correct_below_m();
  g.slot_prior_m = c.slot_prior_m();
  g.imu_heading_noise_rad = c.imu_heading_noise_deg() * std::numbers::pi / 180.0;
  g.heading_smoothing = c.heading_smoothing();
  for (int id : trusted_references(m, formation_from_spec(m.formation()))) g.start_on_slot.insert(id);
  g.innovation_false_alarm = m.integrity().false_alarm();
  return g;
}

}  // namespace swarm::control
