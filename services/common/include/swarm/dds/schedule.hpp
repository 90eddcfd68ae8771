#pragma once
// Reading an emitter schedule sample: header-only, so that what checks samples without a
// participant (positioning's measurement check, its fuzzer) needs no DDS library.

#include "swarm/msg/swarm.h"

#include <algorithm>

namespace swarm::dds {

// A schedule's entry for a drone (nullptr when it does not take part), and whether it emits.
inline const msg::DronePrior* find_participant(const msg::EmitterSchedule& s, int drone) {
  const auto& p = s.participants();
  const auto it = std::find_if(p.begin(), p.end(), [&](const msg::DronePrior& d) { return d.drone() == drone; });
  return it == p.end() ? nullptr : &*it;
}

inline bool emits(const msg::EmitterSchedule& s, int drone) {
  return std::find(s.emitters().begin(), s.emitters().end(), drone) != s.emitters().end();
}

}  // namespace swarm::dds
