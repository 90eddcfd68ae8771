#pragma once
// The flying controller's tuned PID gains: what a flying scenario flies with when its controller
// block gives no speed_pid or heading_pid (the position filter's tuned values are the defaults of
// its fields in scenario.proto). Found by `swarmctl tune scenarios/flight-pid.textproto
// scenarios/flight-circle.textproto --seeds 40 --passes 4`; those two scenarios spell them out.

#include "swarm/scenario/scenario.pb.h"

namespace swarm::control {

// R(t) = kp e + ki Σe + kd Δe on e = I_x (x error) + I_v (relative speed): a speed change (m/s).
scenario::PidGains tuned_speed_pid();
// W(t) = kp e' + ki Σe' + kd Δe' on e' = I_y (y error) + I_ρ Δρ: a turn-rate change (rad/s).
scenario::PidGains tuned_heading_pid();

}  // namespace swarm::control
