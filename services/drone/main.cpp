// swarm-drone: the drone agent (drone_agent.hpp) for an aircraft. It reads the mission only and links
// no simulator (tests/integration/firewall_test.cpp checks its symbols); its hardware today is a
// recorded direction-finder log on an airframe that flies nothing. The simulator's drones are
// swarm-drone-sim (sim_main.cpp).
#include "drone_main.hpp"
#include "replay_sensor.hpp"

#include <spdlog/spdlog.h>

#include <iostream>

namespace {

// One drone whose sensor replays a recorded bearing log and whose airframe flies nothing.
class ReplayHardware : public swarm::drone::DroneHardware {
 public:
  ReplayHardware(int id, swarm::drone::ReplayBearingSource source) : id_(id), sensor_(std::move(source)) {}
  std::vector<swarm::drone::HostedDrone> drones() override { return {{id_, &sensor_, &airframe_}}; }

 private:
  int id_;
  swarm::drone::ReplayBearingSource sensor_;
  swarm::drone::StillAirframe airframe_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm-drone: a SilentSwarm drone agent on an aircraft's sensor (the simulator's drones: swarm-drone-sim)"};
  swarm::drone::DroneCommandLine cli;
  swarm::drone::add_drone_options(app, cli, "scenario or mission file (only its mission part is read)", "seed of the anonymous signal ids (default 1)");
  std::string sensor;
  app.add_option("--sensor", sensor, "replay:FILE (a recorded direction-finder log, JSON lines; the airframe flies nothing)")->required();
  CLI11_PARSE(app, argc, argv);
  if (sensor.rfind("replay:", 0) != 0) {
    std::cerr << "swarm-drone: --sensor must be replay:FILE, not " << sensor << " (simulated drones: swarm-drone-sim)\n";
    return 2;
  }
  if (cli.id < 0) {
    std::cerr << "swarm-drone: --sensor replay:FILE is one drone's log: give --id N\n";
    return 2;
  }
  return swarm::dds::run_service("swarm-drone", cli.common, [&](swarm::dds::StopHook& stop) {
    const swarm::scenario::Mission mission = swarm::dds::load_mission_or_throw(cli.scenario_path);
    const swarm::drone::DroneAgentOptions o = swarm::drone::agent_options(cli, mission, {cli.id}, 1);
    auto source = swarm::drone::ReplayBearingSource::load(sensor.substr(7));  // throws with the file's line on bad input
    spdlog::info("event=sensor kind=replay drone={} file={} rounds={}", cli.id, sensor.substr(7), source.rounds());
    const int id = cli.id;
    return swarm::drone::run_agent(o, [id, source](swarm::dds::Participant&, std::function<void()>) {
      return std::make_unique<ReplayHardware>(id, source);
    }, stop);
  });
}
