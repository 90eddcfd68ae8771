// swarmctl: the one command a SilentSwarm user types. Each command registers its own options
// (commands/); main parses, then runs the one chosen.
#include "commands/command.hpp"
#include "exit_code.hpp"

#include "swarm/dds/shutdown.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

int main(int argc, char** argv) {
  // Logs go to stderr so stdout stays machine-readable.
  spdlog::set_default_logger(spdlog::stderr_color_mt("swarmctl"));
  spdlog::set_pattern("%^[%l]%$ %v");
  using namespace swarm::cli;
  CLI::App app{"swarmctl: bearing-only positioning and formation control for silent UAV swarms"};
  app.require_subcommand(1);
  std::vector<Command> commands;
  for (auto add : {add_locate, add_simulate, add_tune, add_analyze, add_run, add_status, add_echo, add_record, add_replay, add_info, add_plot, add_emissions,
                   add_health})
    for (Command& c : add(app)) commands.push_back(std::move(c));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with code 0; every real usage error exits exit_usage.
    return app.exit(e) == 0 ? exit_ok : exit_usage;
  }
  for (const Command& c : commands) {
    if (!*c.app) continue;
    if (!c.dds) return c.run();
    // Before any DDS thread exists: SIGINT/SIGTERM go to a watcher that stops cleanly.
    swarm::dds::block_shutdown_signals();
    try {
      return c.run();
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return exit_usage;
    }
  }
  return exit_ok;
}
