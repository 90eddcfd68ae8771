#pragma once
// Every topic's sample as JSON (`swarmctl echo`, logs, tests): field names as in the IDL, enums by
// their IDL names.

#include "swarm/msg/swarm.h"

#include <nlohmann/json.hpp>

namespace swarm::cli {

nlohmann::ordered_json to_json(const msg::EmitterSchedule& m);
nlohmann::ordered_json to_json(const msg::EmitterAnnouncement& m);
nlohmann::ordered_json to_json(const msg::BearingMeasurement& m);
nlohmann::ordered_json to_json(const msg::PositionEstimate& m);
nlohmann::ordered_json to_json(const msg::PositionEstimates& m);
nlohmann::ordered_json to_json(const msg::MotionCommand& m);
nlohmann::ordered_json to_json(const msg::MotionCommands& m);
nlohmann::ordered_json to_json(const msg::FormationStatus& m);
nlohmann::ordered_json to_json(const msg::GroundTruth& m);
nlohmann::ordered_json to_json(const msg::ImuState& m);

}  // namespace swarm::cli
