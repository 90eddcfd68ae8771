#pragma once
// Samples as the formation and the simulated drones write them, for the scorers' tests.
#include "swarm/msg/swarm.h"

#include <cstdint>
#include <map>

namespace swarm::cli {

// Round `round` in `phase`, with every drone of `states` in its state.
inline msg::FormationStatus formation_status(int round, msg::FormationPhase phase, const std::map<int, msg::DroneState>& states) {
  msg::FormationStatus s;
  s.round(static_cast<std::uint32_t>(round));
  s.phase(phase);
  for (const auto& [id, state] : states) {
    msg::DroneStatus d;
    d.drone(id);
    d.state(state);
    s.drones().push_back(d);
  }
  return s;
}

// Drone `drone`'s true pose, 10 m east per drone number (the caller sets its round or step).
inline msg::GroundTruth truth_pose(int drone) {
  msg::GroundTruth g;
  g.drone(drone);
  g.x(10.0 * drone);
  return g;
}

}  // namespace swarm::cli
