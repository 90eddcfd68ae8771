#pragma once
// SVG pictures of a mission: trajectories from initial to final positions over the slots, emitters
// of each round marked, and the error per round on a log scale.

#include "swarm/sim/mission.hpp"

#include <string>

namespace swarm::cli {

std::string render_mission_svg(const sim::MissionResult& mission);

}  // namespace swarm::cli
