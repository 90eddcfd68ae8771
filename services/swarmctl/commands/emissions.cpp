// swarmctl emissions: who emitted in a recorded mission, and when.
#include "command.hpp"
#include "emissions_report.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_emissions(CLI::App& app) {
  auto o = std::make_shared<EmissionsReportOptions>();
  auto* cmd = app.add_subcommand("emissions", "Who broke electromagnetic silence in a recorded mission: emissions per drone and round");
  cmd->add_option("recording", o->path, "The .mcap file")->required();
  cmd->add_option("--start", o->range.start_s, "From this many seconds after the recording's first message")->check(finite_range(0.0, 1e9));
  cmd->add_option("--end", o->range.end_s, "Up to this many seconds after the recording's first message")->check(finite_range(0.0, 1e9));
  cmd->add_flag("--json", o->json, "One JSON object");
  return {{cmd, [o] { return run_emissions_report(*o, std::cout, std::cerr); }}};
}

}  // namespace swarm::cli
