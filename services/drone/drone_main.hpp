#pragma once
// What swarm-drone (an aircraft's agent) and swarm-drone-sim (the simulator's drones) share: the
// command line of a drone agent, its options from the mission, and the run with the link watchdog's
// renewals. Each binary adds only its hardware.

#include "drone_agent.hpp"
#include "swarm/dds/service_main.hpp"
#include "swarm/scenario/scenario.pb.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace swarm::drone {

struct DroneCommandLine {
  dds::CommonOptions common;
  std::string scenario_path;
  int id = -1;
  std::string ids_text;
  std::optional<std::uint64_t> seed;
  bool anonymous = false;
  std::string state_file;
  int unmatched_timeout_ms = 4000;
};

// The options every drone agent takes; the helps say what its --scenario file is read for and what
// its --seed draws.
void add_drone_options(CLI::App& app, DroneCommandLine& cli, const std::string& scenario_help, const std::string& seed_help);
// The drones this process hosts (--id or --ids); empty, with a message on `err`, when neither is given.
std::vector<int> hosted_ids(const DroneCommandLine& cli, const char* binary);
// The agent's options: the mission's kind (adjusting, keeping station or flying, the flight's steps),
// the command line's; the signal ids' seed is --seed, else `default_seed`.
DroneAgentOptions agent_options(const DroneCommandLine& cli, const scenario::Mission& mission, std::vector<int> ids, std::uint64_t default_seed);
// Runs the agent until it ends; a link watchdog's kNewParticipant starts the same drones again on a
// new participant from where the last one left them.
int run_agent(DroneAgentOptions options, const DroneAgent::HardwareFactory& make, dds::StopHook& stop);

}  // namespace swarm::drone
