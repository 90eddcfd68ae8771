// swarmctl echo: a topic's samples as JSON lines, live or from a recording.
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
    std::string from;
    RecordingRange range;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("echo", "Print a topic's samples as JSON lines (live, or --from a recording)");
  cmd->add_option("topic", o->topic, "e.g. swarm/position_estimates")->required();
  auto* from = cmd->add_option("--from", o->from, "Read an MCAP recording instead of the bus")->check(CLI::ExistingFile);
  cmd->add_option("--domain", o->observe.domain, "DDS domain (default: $SWARM_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232))->excludes(from);
  cmd->add_option("--count", o->observe.count, "Stop after this many samples")->check(CLI::Range(1L, 1000000000L));
  auto* timeout =
      cmd->add_option("--timeout", o->observe.wait_s, "Stop after this many seconds (0: until Ctrl-C)")->check(finite_range(0.0, 86400.0))->excludes(from);
  cmd->add_option("--profile", o->observe.profile, "Fast DDS XML profile")->excludes(from);
  auto* start = cmd->add_option("--start", o->range.start_s, "With --from: from this many seconds after the recording's first message")
                    ->check(finite_range(0.0, 1e9))
                    ->needs(from);
  cmd->add_option("--end", o->range.end_s, "With --from: up to this many seconds after the recording's first message")
      ->check(finite_range(0.0, 1e9))
      ->needs(from);
  (void)start;
  dds::add_security_option(*cmd);
  return {{cmd,
           [o, timeout, from] {
             if (from->count() > 0) return run_echo_recording(o->from, o->topic, o->range, o->observe.count, std::cout, std::cerr);
             if (timeout->count() == 0) o->observe.wait_s = 0;
             return run_echo(o->topic, o->observe, std::cout, std::cerr);
           },
           true}};
}

}  // namespace swarm::cli
