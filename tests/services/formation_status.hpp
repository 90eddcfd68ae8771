#pragma once
// A formation status as the formation writes it, for the scorers' tests.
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

}  // namespace swarm::cli
