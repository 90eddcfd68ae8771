#include "swarm/control/pid.hpp"

#include <algorithm>

namespace swarm::control {

double DiscretePid::update(double error) {
  integral_ = std::clamp(integral_ + error, -gains_.integral_limit, gains_.integral_limit);
  const double derivative = first_ ? 0.0 : error - previous_;
  first_ = false;
  previous_ = error;
  const double out = gains_.kp * error + gains_.ki * integral_ + gains_.kd * derivative;
  return std::clamp(out, -gains_.output_limit, gains_.output_limit);
}

void DiscretePid::reset() {
  integral_ = 0.0;
  previous_ = 0.0;
  first_ = true;
}

}  // namespace swarm::control
