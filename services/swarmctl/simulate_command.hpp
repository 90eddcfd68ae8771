#pragma once
// `swarmctl simulate SCENARIO`: runs a scenario offline and reports per round, as a table or JSON
// lines, optionally as a Monte Carlo over seeds, optionally with an SVG plot.

#include "swarm/sim/mission.hpp"

#include <iosfwd>
#include <optional>
#include <string>

namespace swarm::cli {

struct SimulateOptions {
  std::string scenario_path;
  bool json = false;
  std::string plot_path;
  int runs = 1;
  sim::MissionOverrides overrides;
};

// Returns the process exit code: 0 converged (every run), 1 not converged, 2 bad scenario.
int run_simulate(const SimulateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace swarm::cli
