// swarmctl health: a container health check on a service's health file.
#include "command.hpp"
#include "exit_code.hpp"
#include "health_command.hpp"

#include <cstdlib>
#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_health(CLI::App& app) {
  struct Options {
    std::string file = std::getenv("SWARM_HEALTH_FILE") ? std::getenv("SWARM_HEALTH_FILE") : "";
    double max_age_s = 5;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("health", "Container health check: is a service's health file fresh?");
  cmd->add_option("file", o->file, "The service's health file (default: $SWARM_HEALTH_FILE)");
  cmd->add_option("--max-age", o->max_age_s, "Seconds since the last beat that still count as healthy")->check(finite_range(0.1, 3600.0));
  return {{cmd, [o] {
             if (o->file.empty()) {
               std::cerr << "swarmctl health: give FILE or set SWARM_HEALTH_FILE\n";
               return static_cast<int>(exit_usage);
             }
             return run_health(o->file, o->max_age_s, std::cout, std::cerr);
           }}};
}

}  // namespace swarm::cli
