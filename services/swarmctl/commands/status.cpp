// swarmctl status: the latest formation status of a running mission.
#include "command.hpp"
#include "observe_command.hpp"

#include "swarm/dds/service_main.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_status(CLI::App& app) {
  auto o = std::make_shared<ObserveOptions>();
  auto* cmd = app.add_subcommand("status", "Print the latest formation status of a running mission");
  cmd->add_option("--domain", o->domain, "DDS domain (default: $SWARM_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  cmd->add_flag("--json", o->json, "As one JSON object");
  cmd->add_option("--wait", o->wait_s, "Seconds to wait for a status")->check(finite_range(0.1, 3600.0));
  cmd->add_option("--profile", o->profile, "Fast DDS XML profile");
  dds::add_security_option(*cmd);
  return {{cmd, [o] { return run_status(*o, std::cout, std::cerr); }, true}};
}

}  // namespace swarm::cli
