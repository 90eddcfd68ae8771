// swarm-drone: the agent on (simulated) drones; see drone_agent.hpp.
#include "drone_agent.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/service_main.hpp"

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"swarm-drone: a SilentSwarm drone agent (simulated airframe and direction finder)"};
  swarm::dds::CommonOptions common;
  swarm::dds::add_common_options(app, common);
  std::string scenario_path, ids_text;
  int id = -1;
  std::optional<std::uint64_t> seed;
  bool anonymous = false;
  app.add_option("--scenario", scenario_path, "scenario file (the simulated truth: initial poses, sensor)")->required()->check(CLI::ExistingFile);
  auto* one = app.add_option("--id", id, "the drone this process is")->check(CLI::Range(0, 1023));
  app.add_option("--ids", ids_text, "several simulated drones in one process: 1-9, 0,2,5")->excludes(one);
  app.add_option("--seed", seed, "truth seed (default: the scenario's)");
  app.add_flag("--anonymous", anonymous, "announce emissions without the emitter number");
  CLI11_PARSE(app, argc, argv);
  if (id < 0 && ids_text.empty()) {
    std::cerr << "swarm-drone: give --id N or --ids LIST\n";
    return 2;
  }
  return swarm::dds::run_service("swarm-drone", common, [&](swarm::dds::StopHook& stop) {
    const swarm::scenario::Scenario s = swarm::dds::load_scenario_or_throw(scenario_path);
    swarm::drone::DroneAgentOptions o;
    o.domain = swarm::dds::resolve_domain(common.domain);
    o.ids = id >= 0 ? std::vector<int>{id} : swarm::dds::parse_id_list(ids_text);
    o.seed = seed.value_or(s.seed());
    o.anonymous = anonymous;
    o.type_information = common.type_information;
    swarm::drone::DroneAgent agent(s, o);
    stop.set([&agent] { agent.stop(); });
    const int rc = agent.run();
    stop.clear();
    return rc;
  });
}
