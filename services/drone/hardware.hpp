#pragma once
// What the drone agent needs from the drone it runs on, and nothing else: a direction-finding sensor
// (BearingSource) and an airframe that flies, emits and reports its own state (Airframe). Each drone
// binary brings its implementations: swarm-drone-sim the simulator's (simulated_drone.hpp, the only
// one that knows the truth), swarm-drone a recorded sensor log (replay_sensor.hpp); a real drone
// implements them from its antenna array and autopilot. The agent never sees a sim:: type.

#include "swarm/control/measurements.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace swarm::drone {

class BearingSource {
 public:
  virtual ~BearingSource() = default;
  // The signals (by the id they carry) the sensor has picked up in `round` so far.
  [[nodiscard]] virtual std::vector<std::uint32_t> heard(int round) const = 0;
  // Bearings or pair angles of the signals heard in `round`, sources named by signal id (the sensor
  // cannot know drone numbers). Empty when nothing usable was heard.
  virtual control::ReceiverMeasurement measure(int round) = 0;
  [[nodiscard]] virtual double sigma_rad() const = 0;  // the sensor's stated noise, 0 = unknown
};

// One IMU reading: speed and heading (ground frame, counter-clockwise from +x).
struct Imu {
  double speed_mps = 0.0;
  double heading_rad = 0.0;
};

// What the leader knows of its own motion along its plan (see swarm.idl's LeaderTrack).
struct Track {
  double speed_mps = 0.0, commanded_speed_mps = 0.0, accel_mps2 = 0.0;
  double heading_rad = 0.0, turn_rate_rad_s = 0.0, commanded_turn_rate_rad_s = 0.0, turn_accel_rad_s2 = 0.0;
};

class Airframe {
 public:
  virtual ~Airframe() = default;
  // Adjusting: flies round `round`'s displacement (formation frame) and holds; returns what was flown.
  virtual positioning::Vec2 move_by(int round, const positioning::Vec2& displacement) = 0;
  // Adjusting: round period `round` has begun (a schedule or a silent period's hold named it). A
  // simulated body drifts (noise.drift_m) for each period since the last; a real one drifts by itself.
  virtual void period_began(int /*round*/) {}
  // Dead-reckoned displacement since start-up (formation frame): what positioning offsets rounds by.
  [[nodiscard]] virtual positioning::Vec2 odometry() const = 0;
  // Emits this round's signal (`step`: the control step, flying).
  virtual void transmit(int round, int step, std::uint32_t signal) = 0;
  // Flying: one control step at the commanded speed and yaw rate, or (the leader) along its own plan.
  virtual void fly(int step, double speed_mps, double yaw_rate_rad_s) = 0;
  virtual void fly_plan(int step) = 0;
  // A reading now, with the IMU's own error: the agent takes one per control step.
  [[nodiscard]] virtual Imu imu() = 0;
  // The leader's own motion, from that reading and its plan; nothing for a follower.
  [[nodiscard]] virtual std::optional<Track> track(int step, const Imu& reading) const = 0;
  // What the airframe needs back after its agent was killed and started again (swarm-drone
  // --state-file). A real autopilot keeps its pose and odometry itself (nothing); the simulator's
  // body lives in the agent's process and is handed back here.
  [[nodiscard]] virtual std::map<std::string, double> remember() const { return {}; }
  virtual void recall(const std::map<std::string, double>& /*memory*/) {}
};

struct HostedDrone {
  int id = 0;
  BearingSource* sensor = nullptr;
  Airframe* airframe = nullptr;
};

// The hardware of every drone a process hosts, made once the agent's participant exists (a
// simulated drone publishes its own truth through it); it outlives the participant.
class DroneHardware {
 public:
  virtual ~DroneHardware() = default;
  [[nodiscard]] virtual std::vector<HostedDrone> drones() = 0;
  // Once the agent has handed back what its airframes remember (or had nothing to give back).
  virtual void start() {}
  // Before the participant goes: whatever must still reach its readers.
  virtual void flush() {}
};

}  // namespace swarm::drone
