// swarm-drone-sim: the drone agent (drone_agent.hpp) on the simulator's drones: airframes, sensors
// and their noise drawn from the whole scenario (its simulation part is the truth they fly in).
// The only drone binary that links libsim; swarm-drone is the aircraft's.
#include "drone_main.hpp"
#include "simulated_drone.hpp"

namespace {

// The simulator's drones of this process: one simulated sky, one SimulatedDrone per id.
class SimulatedHardware : public swarm::drone::DroneHardware {
 public:
  SimulatedHardware(const swarm::scenario::Scenario& s, const std::vector<int>& ids, std::uint64_t seed, swarm::dds::Participant& p,
                    std::function<void()> signal_arrived)
      : sky_(p, std::move(signal_arrived)) {
    for (int id : ids) drones_.push_back(std::make_unique<swarm::drone::SimulatedDrone>(s, id, seed, sky_));
  }
  // The truth before anything (more) moves, for scoring: after a restart, the recalled pose.
  void start() override {
    for (auto& d : drones_) d->publish_pose(0, 0);
  }
  std::vector<swarm::drone::HostedDrone> drones() override {
    std::vector<swarm::drone::HostedDrone> out;
    for (auto& d : drones_) out.push_back({d->id(), d.get(), d.get()});
    return out;
  }
  void flush() override { sky_.flush(); }

 private:
  swarm::drone::SimulatedSky sky_;
  std::vector<std::unique_ptr<swarm::drone::SimulatedDrone>> drones_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm-drone-sim: SilentSwarm drone agents on simulated airframes and direction finders"};
  swarm::drone::DroneCommandLine cli;
  swarm::drone::add_drone_options(app, cli, "scenario file (the mission, and the simulated truth: initial poses, disturbances, seed)",
                                  "truth seed (default: the scenario's simulation.seed)");
  CLI11_PARSE(app, argc, argv);
  const std::vector<int> ids = swarm::drone::hosted_ids(cli, "swarm-drone-sim");
  if (ids.empty()) return 2;
  return swarm::dds::run_service("swarm-drone", cli.common, [&](swarm::dds::StopHook& stop) {
    const swarm::scenario::Scenario s = swarm::dds::load_scenario_or_throw(cli.scenario_path);
    const swarm::drone::DroneAgentOptions o = swarm::drone::agent_options(cli, s.mission(), ids, s.simulation().seed());
    return swarm::drone::run_agent(o, [&s, &o](swarm::dds::Participant& p, std::function<void()> signal_arrived) {
      return std::make_unique<SimulatedHardware>(s, o.ids, o.seed, p, std::move(signal_arrived));
    }, stop);
  });
}
