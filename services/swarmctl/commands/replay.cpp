// swarmctl replay: a .swarmrec recording republished on a domain.
#include "command.hpp"
#include "replay_command.hpp"

#include <iostream>
#include <memory>
#include <sstream>

namespace swarm::cli {

std::vector<Command> add_replay(CLI::App& app) {
  struct Options {
    ReplayOptions replay;
    std::string topics;
  };
  auto o = std::make_shared<Options>();
  ReplayOptions& replay = o->replay;
  auto* cmd = app.add_subcommand("replay", "Republish a .swarmrec recording on a domain");
  cmd->add_option("recording", replay.path, "The .swarmrec file")->required();
  cmd->add_option("--domain", replay.domain, "DDS domain (default: $SWARM_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  auto* speed = cmd->add_option("--speed", replay.speed, "Pace relative to the recording (2 = twice as fast)")->check(finite_range(1e-3, 1e6));
  cmd->add_flag("--as-fast-as-possible", replay.as_fast_as_possible, "No pacing: publish every sample at once")->excludes(speed);
  cmd->add_option("--topics", o->topics, "Only these topics, e.g. swarm/emitter_schedule,swarm/bearing_measurement");
  cmd->add_option("--wait-subscribers", replay.wait_subscribers_s, "Seconds to wait for readers before the first sample")
      ->check(finite_range(0.0, 600.0));
  cmd->add_option("--delay", replay.delay_s, "Seconds between the readers matching and the first sample")->check(finite_range(0.0, 600.0));
  cmd->add_option("--reorder-window", replay.reorder_window_s,
                  "Seconds a sample may have reached the recorder late and still be replayed when it was produced")
      ->check(finite_range(0.0, 3600.0));
  cmd->add_option("--profile", replay.profile, "Fast DDS XML profile");
  return {{cmd,
           [o] {
             std::stringstream list(o->topics);
             for (std::string t; std::getline(list, t, ',');)
               if (!t.empty()) o->replay.topics.push_back(t);
             return run_replay(o->replay, std::cout, std::cerr);
           },
           true}};
}

}  // namespace swarm::cli
