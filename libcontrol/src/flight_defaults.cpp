#include "swarm/control/flight_defaults.hpp"

namespace swarm::control {
namespace {

// R(t) = kp e + ki Σe + kd Δe on e = I_x (x error) + I_v (relative speed): a speed change (m/s).
scenario::PidGains tuned_speed_pid() {
  scenario::PidGains g;
  g.set_kp(0.1008);
  g.set_ki(0.08);
  g.set_kd(0.0294);
  g.set_integral_limit(200);
  g.set_position_weight(1);
  g.set_rate_weight(4.116);
  g.set_output_limit(8);
  return g;
}

// W(t) = kp e' + ki Σe' + kd Δe' on e' = I_y (y error) + I_ρ Δρ: a turn-rate change (rad/s).
scenario::PidGains tuned_heading_pid() {
  scenario::PidGains g;
  g.set_kp(0.3842);
  g.set_ki(0.1098);
  g.set_kd(0);
  g.set_position_weight(0.3);
  g.set_rate_weight(24.5);
  g.set_output_limit(0.4);
  return g;
}

}  // namespace

scenario::Controller flown_controller(const scenario::Controller& controller) {
  scenario::Controller c = controller;
  if (!c.has_speed_pid()) *c.mutable_speed_pid() = tuned_speed_pid();
  if (!c.has_heading_pid()) *c.mutable_heading_pid() = tuned_heading_pid();
  return c;
}

}  // namespace swarm::control
