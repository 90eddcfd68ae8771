#pragma once
// What the drone agent needs from its airframe: a direction-finding sensor (BearingSource) and a
// flight controller that moves and reports its own odometry (Airframe). The simulated drone
// implements both from libsim; a real drone would implement them from its antenna array and autopilot.

#include "swarm/control/measurements.hpp"

#include <cstdint>
#include <vector>

namespace swarm::drone {

class BearingSource {
 public:
  virtual ~BearingSource() = default;
  // How many of `round`'s signals the sensor has picked up so far.
  [[nodiscard]] virtual std::size_t heard(int round) const = 0;
  // Bearings or pair angles of the signals heard in `round`, in the order the signals are listed.
  // Sources are named by signal id (not drone number: the sensor cannot know it).
  virtual control::ReceiverMeasurement measure(int round, const std::vector<std::uint32_t>& signals) = 0;
  [[nodiscard]] virtual double sigma_rad() const = 0;  // the sensor's stated noise, 0 = unknown
};

class Airframe {
 public:
  virtual ~Airframe() = default;
  // Flies a displacement in the formation frame; returns what was actually flown.
  virtual positioning::Vec2 move_by(const positioning::Vec2& displacement) = 0;
  // Dead-reckoned displacement since start-up (formation frame): what positioning offsets rounds by.
  [[nodiscard]] virtual positioning::Vec2 odometry() const = 0;
};

}  // namespace swarm::drone
