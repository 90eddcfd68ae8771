#pragma once
// The JSON-lines schema of `swarmctl locate` (documented in docs/cli.md): one request object in, one
// result object out.

#include "swarm/positioning/locate.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace swarm::cli {

// Parses one request object. Type and shape errors come back as invalid_input/invalid_angle.
positioning::Result<positioning::LocateRequest> parse_locate_request(const nlohmann::json& j);

nlohmann::ordered_json fix_to_json(const nlohmann::json& id, const positioning::Fix& fix);

// {"id":..,"ok":false,"error":{"code":..,"message":..}}
nlohmann::ordered_json error_to_json(const nlohmann::json& id, std::string_view code, const std::string& message);

}  // namespace swarm::cli
