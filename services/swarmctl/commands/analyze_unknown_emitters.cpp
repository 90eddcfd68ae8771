// swarmctl analyze unknown-emitters: contest task 2, how many anonymous emitters identify every receiver.
#include "analyze_command.hpp"
#include "command.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_analyze_unknown_emitters(CLI::App& analyze) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* cmd = analyze.add_subcommand("unknown-emitters", "Contest task 2: how many anonymous emitters identify every receiver?");
  cmd->add_option("--extra", o->extra, "Numbers of anonymous emitters to try, e.g. 1,2,3")->delimiter(',')->check(CLI::Range(1, 7));
  cmd->add_option("--deviation-m", o->deviation_m, "Receivers this far off their slots (seeded directions)")->check(finite_range(0.0, 30.0));
  cmd->add_option("--sigma-deg", o->sigma_deg, "Angle noise σ in degrees")->check(finite_range(0.0, 5.0));
  cmd->add_flag("--bearings", o->bearings, "Measure body-frame bearings instead of pair angles");
  cmd->add_flag("--json", o->json, "One JSON object");
  cmd->add_option("--seed", o->seed, "Random seed for deviations and noise");
  return {{cmd, [o] { return run_analyze_unknown_emitters(*o, std::cout); }}};
}

}  // namespace swarm::cli
