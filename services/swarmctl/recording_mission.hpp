#pragma once
// A recorded mission as the same MissionResult `swarmctl simulate` produces, for `swarmctl plot`:
// rounds from the recorded formation statuses, scored against the recorded sim/ground_truth poses
// (the scorer's side of the firewall, as in `swarmctl run`), over the slots of the mission's
// scenario (attached to the recording, or given); within --start/--end when given.

#include "recording_query.hpp"
#include "swarm/sim/mission.hpp"

#include <optional>
#include <stdexcept>
#include <string>

namespace swarm::cli {

struct RecordedMission {
  sim::MissionResult mission;
  std::string source;        // "recording of domain 7 by swarmctl run, 12.3 s"
  std::string warning;       // a cut-off file (what was read is used), empty otherwise
};

// What went wrong, for the user; `corrupt` when the file holds a corrupt record (the message names
// its byte offset), otherwise it is not a usable recording (unreadable, no scenario, no rounds).
struct RecordingError : std::runtime_error {
  RecordingError(const std::string& what, bool is_corrupt) : std::runtime_error(what), corrupt(is_corrupt) {}
  bool corrupt;
};

// Throws RecordingError.
RecordedMission recorded_mission(const std::string& recording_path, const std::string& scenario_path = "", const RecordingRange& range = {});

}  // namespace swarm::cli
