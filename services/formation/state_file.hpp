#pragma once
// swarm-formation's state file (--state-file): the mission's control::MissionState as JSON, written
// atomically (a temporary file in the same directory, fsync, rename) before every schedule and after
// every report, so that a formation killed at any instant and started again continues the mission
// at the next round with the beliefs it had (docs/operations.md "Faults").

#include "swarm/control/formation.hpp"
#include "swarm/control/mission.hpp"

#include <string>

namespace swarm::formation_service {

// Throws std::runtime_error naming the path and the OS error.
void write_state_file(const std::string& path, const control::MissionState& state);

// Throws std::runtime_error naming what is wrong (not JSON, a missing or wrong field, a drone outside
// `formation`, a non-finite number); a missing file is std::nullopt-like: check exists() first.
control::MissionState read_state_file(const std::string& path, const control::Formation& formation);

}  // namespace swarm::formation_service
