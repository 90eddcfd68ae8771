// swarmctl info: what a .swarmrec recording holds, or every record as a JSON line.
#include "command.hpp"
#include "info_command.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_info(CLI::App& app) {
  struct Options {
    std::string path;
    bool samples = false, json = false, salvage = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("info", "What a .swarmrec recording holds (or --samples: every record as a JSON line)");
  cmd->add_option("recording", o->path, "The .swarmrec file")->required();
  cmd->add_flag("--samples", o->samples, "Every record as a JSON line: receive_ns, topic, sample");
  cmd->add_flag("--json", o->json, "The summary as one JSON object");
  cmd->add_flag("--salvage", o->salvage, "Skip a damaged record to the next one whose length and checksum are right");
  return {{cmd, [o] { return run_info(o->path, o->samples, o->json, o->salvage, std::cout, std::cerr); }}};
}

}  // namespace swarm::cli
