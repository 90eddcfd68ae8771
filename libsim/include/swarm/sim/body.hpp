#pragma once
// The simulated truth of one drone. Only libsim holds these.

#include <Eigen/Core>

namespace swarm::sim {

struct Body {
  int id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world frame, metres (z up)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d attitude = Eigen::Vector3d::Zero();  // roll, pitch, yaw (rad)
  double speed_mps = 0.0;                               // flying scenarios: along the yaw direction
  double turn_rate_rad_s = 0.0;                         // flying scenarios: the yaw rate of the last step
};

struct KinematicLimits {
  double max_speed_mps = 20.0;
  double max_accel_mps2 = 5.0;
  double max_turn_rate_rad_s = 0.5;
};

// Flies from rest at `from` towards `to` along the straight line with a trapezoidal speed profile and
// comes to rest; if `duration_s` is too short it stops where the time runs out (and the controller
// corrects the remainder next round).
Eigen::Vector3d move_towards(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double duration_s,
                             const KinematicLimits& limits);

// Unicycle step for flying scenarios: speed and yaw approach their commands within the acceleration
// and turn-rate limits, then the body advances along its yaw. With `turn_accel_rad_s2` > 0 the yaw
// rate itself changes at most that fast (a leader that eases into its turns); 0: at once.
void fly(Body& body, double speed_command_mps, double yaw_rate_command_rad_s, double dt_s, const KinematicLimits& limits,
         double turn_accel_rad_s2 = 0.0);

}  // namespace swarm::sim
