#pragma once
// A drone of the simulator: a libsim body that flies commands within the scenario's kinematic
// limits, and a simulated sensor that measures the emitters' true poses as received on
// sim/ground_truth (the simulated signal). The truth stays here, in the drone's own process.

#include "bearing_source.hpp"
#include "swarm/scenario/scenario.pb.h"
#include "swarm/sim/body.hpp"
#include "swarm/sim/sensor.hpp"

#include <map>
#include <memory>
#include <random>

namespace swarm::drone {

// The signals of one process's simulated sky: every emitter's true pose per round, by signal.
class SignalField {
 public:
  void add(int round, std::uint32_t signal, const sim::Body& emitter);
  [[nodiscard]] std::size_t count(int round) const;
  [[nodiscard]] const sim::Body* find(int round, std::uint32_t signal) const;
  void forget_before(int round);

 private:
  std::map<int, std::map<std::uint32_t, sim::Body>> rounds_;
};

class SimulatedDrone : public BearingSource, public Airframe {
 public:
  // The initial pose and heading are drawn exactly as `swarmctl simulate` draws them.
  SimulatedDrone(const scenario::Scenario& s, int id, std::uint64_t seed, std::shared_ptr<const SignalField> field);

  [[nodiscard]] std::size_t heard(int round) const override { return field_->count(round); }
  control::ReceiverMeasurement measure(int round, const std::vector<std::uint32_t>& signals) override;
  [[nodiscard]] double sigma_rad() const override { return sensing_.sigma_rad; }

  positioning::Vec2 move_by(const positioning::Vec2& displacement) override;
  [[nodiscard]] positioning::Vec2 odometry() const override { return odometry_; }

  [[nodiscard]] const sim::Body& body() const { return body_; }

 private:
  sim::Body body_;
  sim::SensorModel sensing_;
  sim::BearingSensor sensor_;
  sim::KinematicLimits limits_;
  double round_duration_s_;
  std::mt19937_64 rng_;
  positioning::Vec2 odometry_ = positioning::Vec2::Zero();
  std::shared_ptr<const SignalField> field_;
};

}  // namespace swarm::drone
