#include "drone_main.hpp"

#include "swarm/control/flight_mission.hpp"

#include <algorithm>
#include <iostream>

namespace swarm::drone {

void add_drone_options(CLI::App& app, DroneCommandLine& cli, const std::string& scenario_help, const std::string& seed_help) {
  dds::add_common_options(app, cli.common);
  app.add_option("--scenario", cli.scenario_path, scenario_help)->required()->check(CLI::ExistingFile);
  app.add_option("--seed", cli.seed, seed_help);
  auto* one = app.add_option("--id", cli.id, "the drone this process is")->check(CLI::Range(0, 1023));
  app.add_option("--ids", cli.ids_text, "several drones in one process: 1-9, 0,2,5")->excludes(one);
  app.add_flag("--anonymous", cli.anonymous, "announce emissions without the emitter number");
  app.add_option("--state-file", cli.state_file, "resume from this file when it exists, and keep it current (docs/operations.md \"Faults\")");
  app.add_option("--unmatched-timeout-ms", cli.unmatched_timeout_ms,
                 "scheduled, positioning discovered, and no reader of its measurements for this long: start again on a new "
                 "participant, waiting twice as long each time (0: never)")
      ->capture_default_str()
      ->check(CLI::Range(0, 3600000));
}

std::vector<int> hosted_ids(const DroneCommandLine& cli, const char* binary) {
  if (cli.id >= 0) return {cli.id};
  if (!cli.ids_text.empty()) return dds::parse_id_list(cli.ids_text);
  std::cerr << binary << ": give --id N or --ids LIST\n";
  return {};
}

DroneAgentOptions agent_options(const DroneCommandLine& cli, const scenario::Mission& mission, std::vector<int> ids, std::uint64_t default_seed) {
  DroneAgentOptions o;
  o.domain = dds::resolve_domain(cli.common.domain);
  o.ids = std::move(ids);
  o.seed = cli.seed.value_or(default_seed);
  o.anonymous = cli.anonymous;
  o.flying = mission.has_flight_plan();
  if (o.flying) o.flight_steps = control::plan_steps(mission.flight_plan());
  o.keeps_station = mission.stop().keep_station_rounds() > 0;
  o.type_information = cli.common.type_information;
  o.state_file = cli.state_file;
  o.unmatched_timeout = std::chrono::milliseconds(cli.unmatched_timeout_ms);
  return o;
}

int run_agent(DroneAgentOptions o, const DroneAgent::HardwareFactory& make, dds::StopHook& stop) {
  // The link watchdog's answer (drone_agent.hpp): the same drones again on a new participant, from
  // where the last one left them, waiting twice as long before each further renewal (at most a
  // minute): a pair that never matches is not mended by a storm of participants, and a drone never
  // gives up its mission over it.
  std::optional<DroneState> handed_over;
  constexpr std::chrono::milliseconds kLongestWait{60000};
  while (true) {
    DroneAgent agent(o, make, std::move(handed_over));
    stop.set([&agent] { agent.stop(); });
    const int rc = agent.run();
    stop.clear();
    if (rc != DroneAgent::kNewParticipant) return rc;
    handed_over = agent.snapshot();
    if (o.unmatched_timeout < kLongestWait) o.unmatched_timeout = std::min(2 * o.unmatched_timeout, kLongestWait);
  }
}

}  // namespace swarm::drone
