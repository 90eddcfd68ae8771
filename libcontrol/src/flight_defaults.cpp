#include "swarm/control/flight_defaults.hpp"

namespace swarm::control {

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

}  // namespace swarm::control
