#include "swarm/sim/body.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::sim {

Eigen::Vector3d move_towards(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double duration_s,
                             const KinematicLimits& limits) {
  const Eigen::Vector3d d = to - from;
  const double distance = d.norm();
  if (distance == 0.0) return to;
  const double a = limits.max_accel_mps2, v = limits.max_speed_mps, t = duration_s;
  // Rest-to-rest minimum time over `distance`: triangular if the top speed is never reached.
  const double ramp = v / a;
  const double t_min = distance >= v * ramp ? distance / v + ramp : 2.0 * std::sqrt(distance / a);
  if (t >= t_min) return to;
  // Not reachable in time: the farthest rest-to-rest distance that fits in t.
  const double reach = t >= 2.0 * ramp ? v * (t - ramp) : a * t * t / 4.0;
  return from + d * (reach / distance);
}

void fly(Body& body, double speed_command_mps, double yaw_rate_command_rad_s, double dt_s, const KinematicLimits& limits,
         double turn_accel_rad_s2) {
  const double dv = std::clamp(std::clamp(speed_command_mps, 0.0, limits.max_speed_mps) - body.speed_mps,
                               -limits.max_accel_mps2 * dt_s, limits.max_accel_mps2 * dt_s);
  body.speed_mps += dv;
  double rate = std::clamp(yaw_rate_command_rad_s, -limits.max_turn_rate_rad_s, limits.max_turn_rate_rad_s);
  if (turn_accel_rad_s2 > 0.0)
    rate = body.turn_rate_rad_s + std::clamp(rate - body.turn_rate_rad_s, -turn_accel_rad_s2 * dt_s, turn_accel_rad_s2 * dt_s);
  body.turn_rate_rad_s = rate;
  body.attitude.z() = std::remainder(body.attitude.z() + rate * dt_s, 2.0 * 3.141592653589793);
  body.velocity = Eigen::Vector3d(std::cos(body.attitude.z()), std::sin(body.attitude.z()), 0.0) * body.speed_mps;
  body.position += body.velocity * dt_s;
}

}  // namespace swarm::sim
