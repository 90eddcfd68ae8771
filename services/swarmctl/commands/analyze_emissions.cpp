// swarmctl analyze emissions: accuracy against emissions over emission-control targets.
#include "command.hpp"
#include "emissions_command.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_analyze_emissions(CLI::App& analyze) {
  struct Options {
    EmissionsOptions emissions;
    std::uint64_t seed = 0;
    double sigma_deg = 0;
    int rounds = 0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = analyze.add_subcommand("emissions", "Accuracy against emissions: emission-control targets, seeded runs each");
  cmd->add_option("scenario", o->emissions.scenario_path, "Scenario file (Protobuf text format)")->required();
  cmd->add_option("--targets", o->emissions.targets, "quiet_below_m values to try (m; 0 = off)")
      ->delimiter(',')
      ->check(finite_range(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--runs", o->emissions.runs, "Seeded runs per target")->check(CLI::Range(1, 100000))->capture_default_str();
  auto* seed = cmd->add_option("--seed", o->seed, "First seed (default: the scenario's)");
  auto* sigma = cmd->add_option("--sigma-deg", o->sigma_deg, "Override the bearing noise σ (degrees)")->check(finite_range(0.0, 10.0));
  auto* rounds = cmd->add_option("--rounds", o->rounds, "At most this many rounds (default: the scenario's max_rounds)")->check(CLI::Range(1, 10000));
  cmd->add_flag("--json", o->emissions.json, "One JSON object per target");
  return {{cmd, [o, seed, sigma, rounds] {
             if (*seed) o->emissions.overrides.seed = o->seed;
             if (*sigma) o->emissions.overrides.sigma_deg = o->sigma_deg;
             if (*rounds) o->emissions.overrides.max_rounds = o->rounds;
             return run_analyze_emissions(o->emissions, std::cout, std::cerr);
           }}};
}

}  // namespace swarm::cli
