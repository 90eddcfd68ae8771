#pragma once
// `swarmctl analyze emissions SCENARIO --targets 0.3,0.2,0.1`: how loud the swarm must be for a given
// accuracy. For every emission-control target (emitter_policy.quiet_below_m), seeded runs report the
// emissions spent, the error the controller predicted when it fell silent, the multi-round bound of
// the mission as flown and the final error measured against truth.

#include "swarm/sim/mission.hpp"

#include <iosfwd>
#include <string>
#include <vector>

namespace swarm::cli {

struct EmissionsOptions {
  std::string scenario_path;
  std::vector<double> targets{0.4, 0.3, 0.2, 0.15, 0.1};  // m; 0 = emission control off
  int runs = 50;
  sim::MissionOverrides overrides;
  bool json = false;
};

int run_analyze_emissions(const EmissionsOptions& options, std::ostream& out, std::ostream& err);

}  // namespace swarm::cli
