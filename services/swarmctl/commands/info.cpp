// swarmctl info: what an MCAP recording holds, or every message as a JSON line.
#include "command.hpp"
#include "info_command.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_info(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  auto* cmd = app.add_subcommand("info", "What an MCAP recording holds (or --samples: every message as a JSON line)");
  cmd->add_option("recording", o->path, "The .mcap file")->required();
  cmd->add_flag("--samples", o->samples, "Every message as a JSON line: log_time, publish_time, topic, sequence, sample");
  cmd->add_flag("--json", o->json, "The summary as one JSON object");
  cmd->add_flag("--salvage", o->salvage, "Rewrite a file without a summary (its recorder killed) or with damaged chunks as a whole, indexed file");
  add_range_options(*cmd, o->range);
  return {{cmd, [o] { return run_info(*o, std::cout, std::cerr); }}};
}

}  // namespace swarm::cli
