// swarmctl tune: a flying scenario's PID gains and position filter, by coordinate descent over seeds.
#include "command.hpp"
#include "tune_command.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_tune(CLI::App& app) {
  auto o = std::make_shared<TuneOptions>();
  auto* cmd = app.add_subcommand("tune", "Tune a flying scenario's PID gains and position filter over seeds (coordinate descent)");
  cmd->add_option("scenarios", o->scenario_paths, "Flying scenario files (one set of gains for all)")->required();
  cmd->add_option("--seeds", o->seeds, "Seeds to evaluate every candidate on")->capture_default_str()->check(CLI::Range(1, 10000));
  cmd->add_option("--seed", o->first_seed, "First seed")->capture_default_str();
  cmd->add_option("--passes", o->passes, "Passes over the parameters")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--threads", o->threads, "Threads (seeds are split between them)")->capture_default_str()->check(CLI::Range(1, 64));
  return {{cmd, [o] { return run_tune(*o, std::cout, std::cerr); }}};
}

}  // namespace swarm::cli
