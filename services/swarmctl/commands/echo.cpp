// swarmctl echo: a topic's samples as JSON lines.
#include "command.hpp"
#include "observe_command.hpp"

#include "swarm/dds/service_main.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_echo(CLI::App& app) {
  struct Options {
    ObserveOptions observe;
    std::string topic;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("echo", "Print a topic's samples as JSON lines");
  cmd->add_option("topic", o->topic, "e.g. swarm/position_estimates")->required();
  cmd->add_option("--domain", o->observe.domain, "DDS domain (default: $SWARM_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  cmd->add_option("--count", o->observe.count, "Stop after this many samples")->check(CLI::Range(1L, 1000000000L));
  auto* timeout = cmd->add_option("--timeout", o->observe.wait_s, "Stop after this many seconds (0: until Ctrl-C)")->check(finite_range(0.0, 86400.0));
  cmd->add_option("--profile", o->observe.profile, "Fast DDS XML profile");
  dds::add_security_option(*cmd);
  return {{cmd,
           [o, timeout] {
             if (timeout->count() == 0) o->observe.wait_s = 0;
             return run_echo(o->topic, o->observe, std::cout, std::cerr);
           },
           true}};
}

}  // namespace swarm::cli
