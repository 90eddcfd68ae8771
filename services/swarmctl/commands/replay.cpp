// swarmctl replay: an MCAP recording republished on a domain.
#include "command.hpp"
#include "replay_command.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_replay(CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
  auto* cmd = app.add_subcommand("replay", "Republish an MCAP recording on a domain");
  cmd->add_option("recording", o->path, "The .mcap file")->required();
  cmd->add_option("--domain", o->domain, "DDS domain (default: $SWARM_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  auto* speed = cmd->add_option("--speed", o->speed, "Pace relative to the recording (2 = twice as fast)")->check(finite_range(1e-3, 1e6));
  cmd->add_flag("--as-fast-as-possible", o->as_fast_as_possible, "No pacing: publish every sample at once")->excludes(speed);
  add_range_options(*cmd, o->range);
  cmd->add_option("--wait-subscribers", o->wait_subscribers_s, "Seconds to wait for readers before the first sample")->check(finite_range(0.0, 600.0));
  cmd->add_option("--delay", o->delay_s, "Seconds between the readers matching and the first sample")->check(finite_range(0.0, 600.0));
  cmd->add_option("--reorder-window", o->reorder_window_s, "Seconds a sample may have reached the recorder late and still be replayed when it was produced")
      ->check(finite_range(0.0, 3600.0));
  cmd->add_option("--profile", o->profile, "Fast DDS XML profile");
  return {{cmd, [o] { return run_replay(*o, std::cout, std::cerr); }, true}};
}

}  // namespace swarm::cli
