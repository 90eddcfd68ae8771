#pragma once
// Which drones each discovered participant hosts (its user data "swarm-drone ids=…"), as both
// formation services keep it, and what a participant that leaves takes with it.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace swarm::formation_service {

using DronesByPeer = std::map<std::string, std::vector<int>>;  // participant GUID → its drones

// Forgets participant `guid` and returns the drones it hosted that no other participant hosts: the
// ones its leaving loses. A drone agent restarted while its old participant's lease runs out is
// hosted by the new one already (discovered first): that drone is logged as moved, not lost (lost,
// it would stay lost: the discovery that takes a drone back has come already).
inline std::vector<int> drones_lost_with(DronesByPeer& peers, const std::string& guid) {
  const auto it = peers.find(guid);
  if (it == peers.end()) return {};
  const std::vector<int> hosted = it->second;
  peers.erase(it);
  std::vector<int> lost;
  for (int id : hosted) {
    const bool elsewhere = std::any_of(peers.begin(), peers.end(), [&](const auto& kv) {
      return std::find(kv.second.begin(), kv.second.end(), id) != kv.second.end();
    });
    if (elsewhere) spdlog::info("event=drone_moved drone={} guid={} detail=\"its old participant left; a newer one hosts it\"", id, guid);
    else lost.push_back(id);
  }
  return lost;
}

}  // namespace swarm::formation_service
