// swarm-drone: the drone agent (drone_agent.hpp) on the simulator's drones, or on a recorded sensor.
#include "drone_agent.hpp"
#include "replay_sensor.hpp"
#include "simulated_drone.hpp"
#include "swarm/control/flight_mission.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/service_main.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <iostream>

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
  CLI::App app{"swarm-drone: a SilentSwarm drone agent (simulated airframe and direction finder, or a recorded sensor)"};
  swarm::dds::CommonOptions common;
  swarm::dds::add_common_options(app, common);
  std::string scenario_path, ids_text, sensor = "sim";
  int id = -1;
  std::optional<std::uint64_t> seed;
  bool anonymous = false;
  app.add_option("--scenario", scenario_path, "scenario file (the simulated truth: initial poses, sensor)")->required()->check(CLI::ExistingFile);
  auto* one = app.add_option("--id", id, "the drone this process is")->check(CLI::Range(0, 1023));
  app.add_option("--ids", ids_text, "several simulated drones in one process: 1-9, 0,2,5")->excludes(one);
  app.add_option("--seed", seed, "truth seed (default: the scenario's)");
  app.add_flag("--anonymous", anonymous, "announce emissions without the emitter number");
  std::string state_file;
  app.add_option("--state-file", state_file, "resume from this file when it exists, and keep it current (docs/operations.md \"Faults\")");
  int unmatched_timeout_ms = 4000;
  app.add_option("--unmatched-timeout-ms", unmatched_timeout_ms,
                 "scheduled, positioning discovered, and no reader of its measurements for this long: start again on a new "
                 "participant, waiting twice as long each time (0: never)")
      ->capture_default_str()
      ->check(CLI::Range(0, 3600000));
  app.add_option("--sensor", sensor, "sim (the simulator's drone), or replay:FILE (recorded bearings as JSON lines; flies nothing)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (id < 0 && ids_text.empty()) {
    std::cerr << "swarm-drone: give --id N or --ids LIST\n";
    return 2;
  }
  const bool replay = sensor.rfind("replay:", 0) == 0;
  if (!replay && sensor != "sim") {
    std::cerr << "swarm-drone: --sensor must be sim or replay:FILE, not " << sensor << "\n";
    return 2;
  }
  if (replay && id < 0) {
    std::cerr << "swarm-drone: --sensor replay:FILE is one drone's log: give --id N\n";
    return 2;
  }
  return swarm::dds::run_service("swarm-drone", common, [&](swarm::dds::StopHook& stop) {
    const swarm::scenario::Scenario s = swarm::dds::load_scenario_or_throw(scenario_path);
    swarm::drone::DroneAgentOptions o;
    o.domain = swarm::dds::resolve_domain(common.domain);
    o.ids = id >= 0 ? std::vector<int>{id} : swarm::dds::parse_id_list(ids_text);
    o.seed = seed.value_or(s.seed());
    o.anonymous = anonymous;
    o.flying = s.has_flight_plan();
    if (o.flying) o.flight_steps = swarm::control::plan_steps(s.flight_plan());
    o.keeps_station = s.stop().keep_station_rounds() > 0;
    o.type_information = common.type_information;
    o.state_file = state_file;
    o.unmatched_timeout = std::chrono::milliseconds(unmatched_timeout_ms);
    swarm::drone::DroneAgent::HardwareFactory make;
    if (replay) {
      auto source = swarm::drone::ReplayBearingSource::load(sensor.substr(7));  // throws with the file's line on bad input
      spdlog::info("event=sensor kind=replay drone={} file={} rounds={}", id, sensor.substr(7), source.rounds());
      make = [&, source](swarm::dds::Participant&, std::function<void()>) { return std::make_unique<ReplayHardware>(id, source); };
    } else {
      make = [&](swarm::dds::Participant& p, std::function<void()> signal_arrived) {
        return std::make_unique<SimulatedHardware>(s, o.ids, o.seed, p, std::move(signal_arrived));
      };
    }
    // The link watchdog's answer (drone_agent.hpp): the same drones again on a new participant, from
    // where the last one left them, waiting twice as long before each further renewal (at most a
    // minute): a pair that never matches is not mended by a storm of participants, and a drone never
    // gives up its mission over it.
    std::optional<swarm::drone::DroneState> handed_over;
    constexpr std::chrono::milliseconds kLongestWait{60000};
    while (true) {
      swarm::drone::DroneAgent agent(o, make, std::move(handed_over));
      stop.set([&agent] { agent.stop(); });
      const int rc = agent.run();
      stop.clear();
      if (rc != swarm::drone::DroneAgent::kNewParticipant) return rc;
      handed_over = agent.snapshot();
      if (o.unmatched_timeout < kLongestWait) o.unmatched_timeout = std::min(2 * o.unmatched_timeout, kLongestWait);
    }
  });
}
