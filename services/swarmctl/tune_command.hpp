#pragma once
// `swarmctl tune SCENARIO...`: tunes flying scenarios' PID gains and position filter over seeds, by
// coordinate descent on one objective (see tune_command.cpp), and prints the tuned `controller`
// block with its evaluation. The tuned gains in scenarios/flight-pid.textproto come from this command.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace swarm::cli {

struct TuneOptions {
  std::vector<std::string> scenario_paths;  // one set of gains for all of them (the first one's are the start)
  int seeds = 50;
  std::uint64_t first_seed = 1;
  int passes = 4;
  int threads = 2;
};

// 0 tuned (the result meets every flight target), 1 tuned but a target is missed, 2 bad input.
int run_tune(const TuneOptions& options, std::ostream& out, std::ostream& err);

}  // namespace swarm::cli
