#pragma once
// The picture of a mission, for `swarmctl simulate --plot` and `swarmctl plot FILE.mcap` alike:
// trajectories over the slots (where emitters stood ringed), the true slot error per round on a log
// scale with the controller's own estimate beside it, which drones emitted in which round, and a
// snapshot of the formation after each round (up to 16, spread over the mission).

#include "swarm/sim/mission.hpp"

#include <string>

namespace swarm::cli {

// `source` is a line under the title saying where the data comes from (may be empty).
std::string render_mission_svg(const sim::MissionResult& mission, const std::string& source = "");

}  // namespace swarm::cli
