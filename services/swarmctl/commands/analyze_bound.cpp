// swarmctl analyze bound: the multi-round Cramér-Rao bound of every drone's final position.
#include "bound_command.hpp"
#include "command.hpp"
#include "overrides.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_analyze_bound(CLI::App& analyze) {
  struct Options {
    BoundOptions bound;
    Overrides overrides;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = analyze.add_subcommand("bound", "The multi-round Cramér-Rao bound of every drone's final position, for a mission as flown");
  cmd->add_option("scenario", o->bound.scenario_path, "Scenario file (Protobuf text format)")->required();
  o->overrides.add_to(*cmd, {.sigma = true, .rounds = true});
  cmd->add_flag("--json", o->bound.json, "One JSON object per drone, then a summary");
  return {{cmd, [o] {
             o->overrides.apply(o->bound.overrides);
             return run_analyze_bound(o->bound, std::cout, std::cerr);
           }}};
}

}  // namespace swarm::cli
