#pragma once
// The flying controller's tuned PID gains: what a flying scenario flies with when its controller
// block gives no speed_pid or heading_pid (the position filter's tuned values are the defaults of
// its fields in scenario.proto). Found by `swarmctl tune scenarios/flight-pid.textproto
// scenarios/flight-circle.textproto --seeds 40 --passes 4`; those two scenarios spell them out.

#include "swarm/scenario/scenario.pb.h"

namespace swarm::control {

// The controller a flight flies: `controller` with the tuned speed_pid and heading_pid where it
// gives none (a block that is given is kept as given).
scenario::Controller flown_controller(const scenario::Controller& controller);

}  // namespace swarm::control
