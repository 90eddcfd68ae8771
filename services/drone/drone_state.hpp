#pragma once
// swarm-drone's state file (--state-file): what a drone agent killed at any instant needs to go on
// where it was, per hosted drone: the last round it took part in, the last command it flew, the next
// control step, and what its airframe asks to carry over (the simulator's body and odometry; a real
// autopilot keeps its own). Written atomically after every change (docs/operations.md "Faults").

#include <map>
#include <string>
#include <vector>

namespace swarm::drone {

struct HostedState {
  int last_participated = 0;
  int last_commanded = 0;
  int next_step = 0;
  std::map<std::string, double> airframe;  // Airframe::remember()
};
using DroneState = std::map<int, HostedState>;  // by drone id

// Throws std::runtime_error naming the path and the OS error.
void write_drone_state(const std::string& path, const DroneState& state);

// Throws std::runtime_error naming what is wrong (not JSON, a missing or wrong field, a non-finite
// number, or drones other than `ids`: a state file belongs to one process's drones).
DroneState read_drone_state(const std::string& path, const std::vector<int>& ids);

}  // namespace swarm::drone
