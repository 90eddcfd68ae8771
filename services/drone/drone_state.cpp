#include "drone_state.hpp"

#include "swarm/state/state_file_io.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

namespace swarm::drone {
namespace {

using nlohmann::json;
constexpr int kVersion = 1;
using state::kMaxCount;

}  // namespace

void write_drone_state(const std::string& path, const DroneState& state) {
  json drones = json::array();
  for (const auto& [id, h] : state)
    drones.push_back({{"drone", id},
                      {"last_participated", h.last_participated},
                      {"last_commanded", h.last_commanded},
                      {"next_step", h.next_step},
                      {"airframe", h.airframe}});
  // Not fsynced: it must survive a killed process (the page cache does), and it is written up to
  // every control step of every hosted drone.
  state::write_atomically(path, json{{"version", kVersion}, {"drones", drones}}.dump() + "\n", false);
}

DroneState read_drone_state(const std::string& path, const std::vector<int>& ids) {
  const json j = state::read_object(path);
  const state::Fields top(j, path, "state");
  top.expect_version(kVersion);
  const json& drones = top.array("drones");
  DroneState out;
  for (std::size_t i = 0; i < drones.size(); ++i) {
    const state::Fields d(drones[i], path, fmt::format("drones[{}]", i));
    const int id = static_cast<int>(d.integer("drone", 0, 1023));
    HostedState h;
    h.last_participated = static_cast<int>(d.integer("last_participated", 0, kMaxCount));
    h.last_commanded = static_cast<int>(d.integer("last_commanded", 0, kMaxCount));
    h.next_step = static_cast<int>(d.integer("next_step", 0, kMaxCount));
    if (h.last_commanded > h.last_participated) d.bad(".last_commanded is after .last_participated");
    for (const auto& [key, value] : d.object("airframe").items()) {
      if (!value.is_number() || !std::isfinite(value.get<double>())) d.bad(fmt::format(".airframe.{} must be a finite number", key));
      h.airframe[key] = value.get<double>();
    }
    if (!out.emplace(id, h).second) d.bad(fmt::format(".drone = {} is listed twice", id));
  }
  std::vector<int> listed;
  for (const auto& [id, h] : out) listed.push_back(id);
  std::vector<int> wanted = ids;
  std::sort(wanted.begin(), wanted.end());
  if (listed != wanted)
    top.bad(fmt::format("holds drones [{}], this process hosts [{}]", fmt::join(listed, ","), fmt::join(wanted, ",")));
  return out;
}

}  // namespace swarm::drone
