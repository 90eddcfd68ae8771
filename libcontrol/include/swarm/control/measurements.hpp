#pragma once
// What crosses the firewall into control: the round's schedule and each receiver's measurements,
// and what comes back out: motion commands. No truth in any of these.

#include "swarm/positioning/measurement.hpp"

#include <map>
#include <vector>

namespace swarm::control {

struct ReceiverMeasurement {
  int receiver = 0;
  std::vector<positioning::PairAngle> angles;  // emitter ids as SourceRef
  std::vector<positioning::Bearing> bearings;
};

struct RoundMeasurements {
  int round = 0;
  std::vector<int> emitters;  // the schedule the measurements answer
  std::vector<ReceiverMeasurement> receivers;
  // Each drone's dead-reckoned displacement since it started (formation frame, m), as it reports it.
  // The cooperative window offsets past rounds by the difference.
  std::map<int, positioning::Vec2> odometry;
};

struct MotionCommand {
  int drone = 0;
  positioning::Vec2 displacement = positioning::Vec2::Zero();  // formation frame, metres
};

}  // namespace swarm::control
