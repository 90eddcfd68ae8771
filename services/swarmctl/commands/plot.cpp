// swarmctl plot: a recorded mission drawn as SVG.
#include "command.hpp"
#include "plot_command.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_plot(CLI::App& app) {
  auto o = std::make_shared<PlotOptions>();
  auto* cmd = app.add_subcommand("plot", "Draw a recorded mission as SVG: trajectories, error per round, emitters, snapshots");
  cmd->add_option("recording", o->input, "The .mcap file")->required();
  cmd->add_option("-o,--output", o->output, "The SVG to write")->required();
  cmd->add_option("--scenario", o->scenario, "The mission's scenario (default: the one stored in the recording)")->check(CLI::ExistingFile);
  cmd->add_option("--start", o->range.start_s, "From this many seconds after the recording's first message")->check(finite_range(0.0, 1e9));
  cmd->add_option("--end", o->range.end_s, "Up to this many seconds after the recording's first message")->check(finite_range(0.0, 1e9));
  return {{cmd, [o] { return run_plot(*o, std::cout, std::cerr); }}};
}

}  // namespace swarm::cli
