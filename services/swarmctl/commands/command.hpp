#pragma once
// One swarmctl command: the subcommand it registered its options on and what it runs once parsed.
// Each command lives in a file of its own here (add_<command>), and main lists them once.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace swarm::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
  // It talks DDS: shutdown signals go to the watcher before any DDS thread starts, and an exception
  // ends it with exit_usage and the message.
  bool dds = false;
};

// CLI::Range lets NaN through (every comparison with it is false): a number, finite and in [lo, hi].
CLI::Validator finite_range(double lo, double hi);

// Each registers its subcommand on the app it is given (analyze's on the analyze group) and returns
// the commands it added.
using AddCommands = std::vector<Command>(CLI::App& parent);
AddCommands add_locate, add_simulate, add_tune, add_analyze, add_run, add_status, add_echo, add_record, add_replay, add_info, add_plot, add_emissions,
    add_health;
AddCommands add_analyze_unknown_emitters, add_analyze_bound, add_analyze_integrity, add_analyze_emissions;

}  // namespace swarm::cli
