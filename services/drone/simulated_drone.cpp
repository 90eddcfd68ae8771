#include "simulated_drone.hpp"

#include "swarm/control/scenario_config.hpp"
#include "swarm/sim/mission.hpp"

#include <numbers>

namespace swarm::drone {

void SignalField::add(int round, std::uint32_t signal, const sim::Body& emitter) { rounds_[round][signal] = emitter; }

std::size_t SignalField::count(int round) const {
  const auto it = rounds_.find(round);
  return it == rounds_.end() ? 0 : it->second.size();
}

const sim::Body* SignalField::find(int round, std::uint32_t signal) const {
  const auto it = rounds_.find(round);
  if (it == rounds_.end()) return nullptr;
  const auto s = it->second.find(signal);
  return s == it->second.end() ? nullptr : &s->second;
}

void SignalField::forget_before(int round) { rounds_.erase(rounds_.begin(), rounds_.lower_bound(round)); }

SimulatedDrone::SimulatedDrone(const scenario::Scenario& s, int id, std::uint64_t seed, std::shared_ptr<const SignalField> field)
    : sensing_(sim::sensor_model(s)),
      sensor_(sensing_),
      limits_(sim::kinematic_limits(s)),
      round_duration_s_(s.kinematics().round_duration_s()),
      rng_(seed ^ (0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(id + 1))),
      field_(std::move(field)) {
  // As sim::run_adjustment_mission: positions from the scenario, headings from one generator drawn
  // in drone order, so the same seed gives the same truth.
  const control::Formation formation = control::formation_from_spec(s.formation());
  std::mt19937_64 headings(seed);
  std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
  for (const auto& [other, p] : sim::initial_positions(s, formation, seed)) {
    const double yaw = heading(headings);
    if (other != id) continue;
    body_.id = id;
    body_.position = Eigen::Vector3d(p.x(), p.y(), s.kinematics().altitude_m());
    body_.attitude.z() = yaw;
  }
}

control::ReceiverMeasurement SimulatedDrone::measure(int round, const std::vector<std::uint32_t>& signals) {
  std::vector<sim::Body> heard;
  for (std::uint32_t signal : signals)
    if (const sim::Body* e = field_->find(round, signal)) {
      sim::Body b = *e;
      b.id = static_cast<int>(signal);  // the sensor names what it hears by signal
      heard.push_back(b);
    }
  std::vector<const sim::Body*> emitters;
  for (const sim::Body& b : heard) emitters.push_back(&b);
  return sensor_.measure(body_, emitters, rng_);
}

positioning::Vec2 SimulatedDrone::move_by(const positioning::Vec2& d) {
  const Eigen::Vector3d from = body_.position;
  body_.position = sim::move_towards(from, from + Eigen::Vector3d(d.x(), d.y(), 0.0), round_duration_s_, limits_);
  // Noise-free dead reckoning: what the airframe flew.
  const positioning::Vec2 flown = (body_.position - from).head<2>();
  odometry_ += flown;
  return flown;
}

}  // namespace swarm::drone
