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

std::vector<Command> add_locate(CLI::App& app);
std::vector<Command> add_simulate(CLI::App& app);
std::vector<Command> add_tune(CLI::App& app);
std::vector<Command> add_analyze(CLI::App& app);  // its subcommands, each from its own file:
std::vector<Command> add_analyze_unknown_emitters(CLI::App& analyze);
std::vector<Command> add_analyze_bound(CLI::App& analyze);
std::vector<Command> add_analyze_integrity(CLI::App& analyze);
std::vector<Command> add_analyze_emissions(CLI::App& analyze);
std::vector<Command> add_run(CLI::App& app);
std::vector<Command> add_status(CLI::App& app);
std::vector<Command> add_echo(CLI::App& app);
std::vector<Command> add_record(CLI::App& app);
std::vector<Command> add_replay(CLI::App& app);
std::vector<Command> add_info(CLI::App& app);
std::vector<Command> add_plot(CLI::App& app);
std::vector<Command> add_health(CLI::App& app);

}  // namespace swarm::cli
