// swarmctl analyze emissions: accuracy against emissions over emission-control targets.
#include "command.hpp"
#include "emissions_command.hpp"
#include "overrides.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_analyze_emissions(CLI::App& analyze) {
  struct Options {
    EmissionsOptions emissions;
    Overrides overrides;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = analyze.add_subcommand("emissions", "Accuracy against emissions: emission-control targets, seeded runs each");
  cmd->add_option("scenario", o->emissions.scenario_path, "Scenario file (Protobuf text format)")->required();
  cmd->add_option("--targets", o->emissions.targets, "quiet_below_m values to try (m; 0 = off)")
      ->delimiter(',')
      ->check(finite_range(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--runs", o->emissions.runs, "Seeded runs per target")->check(CLI::Range(1, 100000))->capture_default_str();
  o->overrides.add_to(*cmd, {.sigma = true, .rounds = true, .seed_help = "First seed (default: the scenario's)",
                             .rounds_help = "At most this many rounds (default: the scenario's max_rounds)"});
  cmd->add_flag("--json", o->emissions.json, "One JSON object per target");
  return {{cmd, [o] {
             o->overrides.apply(o->emissions.overrides);
             return run_analyze_emissions(o->emissions, std::cout, std::cerr);
           }}};
}

}  // namespace swarm::cli
