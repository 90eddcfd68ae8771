// swarmctl analyze bound: the multi-round Cramér-Rao bound of every drone's final position.
#include "bound_command.hpp"
#include "command.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_analyze_bound(CLI::App& analyze) {
  struct Options {
    BoundOptions bound;
    std::uint64_t seed = 0;
    double sigma_deg = 0;
    int rounds = 0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = analyze.add_subcommand("bound", "The multi-round Cramér-Rao bound of every drone's final position, for a mission as flown");
  cmd->add_option("scenario", o->bound.scenario_path, "Scenario file (Protobuf text format)")->required();
  auto* seed = cmd->add_option("--seed", o->seed, "Random seed (default: the scenario's)");
  auto* sigma = cmd->add_option("--sigma-deg", o->sigma_deg, "Override the bearing noise σ (degrees)")->check(finite_range(0.0, 10.0));
  auto* rounds = cmd->add_option("--rounds", o->rounds, "Rounds to fly (default: the scenario's max_rounds)")->check(CLI::Range(1, 10000));
  cmd->add_flag("--json", o->bound.json, "One JSON object per drone, then a summary");
  return {{cmd, [o, seed, sigma, rounds] {
             if (*seed) o->bound.overrides.seed = o->seed;
             if (*sigma) o->bound.overrides.sigma_deg = o->sigma_deg;
             if (*rounds) o->bound.overrides.max_rounds = o->rounds;
             return run_analyze_bound(o->bound, std::cout, std::cerr);
           }}};
}

}  // namespace swarm::cli
