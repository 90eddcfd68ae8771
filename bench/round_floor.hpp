#pragma once
// The DDS floor of a round (bench/dds_round_latency): the services' round as the same processes,
// participants, topics, QoS and sample sizes carry it, with nothing computed. A hub (the formation's
// place) writes the schedule; every drone process answers it as the agents do (emitters: an
// announcement and the simulated signal on sim/emission; listeners: one measurement each once the
// round's signals are in); a solver (positioning's place) writes the round's estimates once every
// listener has reported; the hub's round ends when they arrive, and it writes the round's commands.
// The round between the services' round and this one is what the services add: the emitter policy,
// the solve, their bookkeeping and logs. SWARM_FLOOR_IN_LISTENER=1 in the environment answers each
// sample on Fast DDS's listener thread instead of a logic thread, SWARM_FLOOR_SIGNAL_OFF_PATH=1 has
// the listeners measure without waiting for the simulated signals (designs measured:
// docs/results/2026-12-22-round-latency.md).

#include <map>
#include <string>

namespace swarm::bench {

struct FloorNumbers {
  int drones = 0, per_process = 0, rounds = 0;
  double p50_ms = 0, p99_ms = 0, mean_ms = 0;
  double rounds_per_s = 0;
  double cpu_ms_per_drone_round = 0;  // the drone processes', start-up included (as the missions')
  bool ok = false;                    // the hub finished and reported
};

// Runs one floor mission: `drones` in processes of `per_process`, `emitters` a round (the origin
// and the rest rotating), `rounds` measured after 20 unmeasured ones. `self` is this executable,
// started again with --floor-role.
FloorNumbers round_floor(const std::string& self, int drones, int per_process, int emitters, int rounds, int domain,
                         const std::map<std::string, std::string>& env, const std::string& dir);

// The child processes' entry: `--floor-role hub|solver|drones ...` (argv as main got it).
int floor_role(int argc, char** argv);

}  // namespace swarm::bench
