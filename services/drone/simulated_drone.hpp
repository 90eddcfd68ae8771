#pragma once
// A drone of the simulator: a libsim body that flies commands within the scenario's kinematic limits,
// a simulated sensor that measures the emitters' true poses as received on sim/emission (the
// simulated signal), and an IMU with the scenario's yaw jitter. It publishes its own truth (the
// signal when it emits, its pose after every move for scoring); the truth stays in this process.
// Noise comes from per-drone streams (libsim airframe.hpp), so it measures what the offline mission
// measures.

#include "hardware.hpp"
#include "swarm/control/flight_mission.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/scenario/scenario.pb.h"
#include "swarm/sim/airframe.hpp"
#include "swarm/sim/body.hpp"
#include "swarm/sim/sensor.hpp"

#include <functional>
#include <map>
#include <mutex>
#include <memory>
#include <optional>
#include <random>

namespace swarm::drone {

// The simulated sky of one process: every emitter's true pose per round, by signal, from
// sim/emission; and the writers the simulated drones publish their signals and truth with.
class SimulatedSky {
 public:
  // `on_signal` runs (on the reader's thread) whenever a signal arrives, so the agent can act.
  SimulatedSky(dds::Participant& participant, std::function<void()> on_signal);
  void publish(const msg::GroundTruth& g);  // a pose, for scoring (sim/ground_truth)
  void emit(const msg::GroundTruth& g);     // a signal (sim/emission)
  void flush();  // the final poses must reach the scorer before the participant goes
  [[nodiscard]] std::vector<std::pair<std::uint32_t, sim::Body>> signals(int round) const;
  void forget_before(int round);

 private:
  mutable std::mutex mutex_;
  std::map<int, std::map<std::uint32_t, sim::Body>> rounds_;
  std::optional<dds::Participant::Writer<msg::GroundTruth>> truth_;
  std::optional<dds::Participant::Writer<msg::GroundTruth>> emission_;
};

class SimulatedDrone : public BearingSource, public Airframe {
 public:
  // The initial pose is drawn exactly as `swarmctl simulate` draws it.
  SimulatedDrone(const scenario::Scenario& s, int id, std::uint64_t seed, SimulatedSky& sky);

  [[nodiscard]] std::vector<std::uint32_t> heard(int round) const override;
  control::ReceiverMeasurement measure(int round) override;
  [[nodiscard]] double sigma_rad() const override { return sensing_.sigma_rad; }

  positioning::Vec2 move_by(int round, const positioning::Vec2& displacement) override;
  void period_began(int round) override;
  [[nodiscard]] positioning::Vec2 odometry() const override { return odometry_; }
  void transmit(int round, int step, std::uint32_t signal) override;
  void fly(int step, double speed_mps, double yaw_rate_rad_s) override;
  void fly_plan(int step) override;
  [[nodiscard]] Imu imu() override;
  [[nodiscard]] std::optional<Track> track(int step, const Imu& reading) const override;
  // Its body (pose, speed, turn rate) and odometry: the simulated airframe does not jump back to
  // its initial pose when its agent is restarted. The noise streams start a new generation.
  [[nodiscard]] std::map<std::string, double> remember() const override;
  void recall(const std::map<std::string, double>& memory) override;

  // Its pose now, for scoring (round, or control step when flying).
  void publish_pose(int round, int step);
  [[nodiscard]] int id() const { return id_; }

 private:
  [[nodiscard]] msg::GroundTruth truth(int round, int step) const;  // its pose now, as a sim/ground_truth sample

  int id_;
  bool leader_;
  sim::Body body_;
  sim::SensorModel sensing_;
  sim::BearingSensor sensor_;
  sim::KinematicLimits limits_;
  sim::LeaderLimits leader_limits_;
  std::vector<control::LegSpan> legs_;
  double dt_s_ = 0.1;
  double round_duration_s_;
  double drift_m_ = 0.0;   // noise.drift_m; 0 for the references (the frame's own)
  int drifted_to_ = 1;        // the last round period whose drift the body took (period 1 has none)
  std::uint64_t seed_;
  int generation_ = 0;  // restarts of its agent: a new noise stream each
  std::mt19937_64 sensor_rng_, imu_rng_;
  positioning::Vec2 odometry_ = positioning::Vec2::Zero();
  SimulatedSky& sky_;
};

}  // namespace swarm::drone
