#pragma once
// Loads a scenario file (Protobuf text format) and validates it. Errors name the file, the line and
// column, and the field, for syntax and semantic errors alike.

#include "swarm/scenario/scenario.pb.h"

#include <cstddef>
#include <optional>
#include <string>

namespace swarm::scenario {

// The limits a scenario must keep (validated, with the field named): one formation is at most the
// IDL's MAX_DRONES; lengths (radii, spacings, slot and initial coordinates) at most 100 km, so that
// every square stays far from overflow; a file at most 16 MiB.
inline constexpr int kMaxDrones = 1024;
inline constexpr int kMaxDroneId = 1'000'000;
inline constexpr double kMaxLengthM = 1e5;
inline constexpr std::size_t kMaxFileBytes = std::size_t{16} << 20;

struct LoadError {
  std::string file;
  int line = 0;    // 1-based; 0 when the error is about the file as a whole
  int column = 0;  // 1-based
  std::string field;  // dotted path, e.g. "formation.circle.radius_m"
  std::string message;

  [[nodiscard]] std::string what() const;
};

// Reads and validates `path`. On success fills `out`.
std::optional<LoadError> load_scenario(const std::string& path, Scenario& out);

// The same for text already in memory; `name` stands for the file in messages.
std::optional<LoadError> parse_scenario(const std::string& text, const std::string& name, Scenario& out);

// A scenario file's mission only (what the services read): loaded and validated as a whole, the
// simulation part (initial positions, seed, disturbances) is dropped before anything is returned.
std::optional<LoadError> load_mission(const std::string& path, Mission& out);

// The ids of the drones the formation defines, in slot order.
std::vector<int> formation_ids(const Formation& formation);

}  // namespace swarm::scenario
