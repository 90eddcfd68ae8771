#include "swarm/control/frames.hpp"

#include <cmath>

namespace swarm::control {

Eigen::Matrix3d body_from_formation(double roll, double pitch, double yaw) {
  const double cf = std::cos(roll), sf = std::sin(roll);
  const double ct = std::cos(pitch), st = std::sin(pitch);
  const double cp = std::cos(yaw), sp = std::sin(yaw);
  Eigen::Matrix3d r;
  // Seed eq. (18), row by row.
  r << ct * cp, ct * sp, -st,
       sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct,
       cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct;
  return r;
}

Eigen::Matrix3d formation_from_ground(double track_azimuth, double track_tilt) {
  const double cm = std::cos(track_tilt), sm = std::sin(track_tilt);
  const double cf = std::cos(track_azimuth), sf = std::sin(track_azimuth);
  Eigen::Matrix3d r;
  // Seed eq. (19).
  r << cm * cf, sf, sm * cf,
       -cm * sf, cf, -sm * sf,
       -sm, 0.0, cm;
  return r;
}

Eigen::Vector2d to_formation(const Eigen::Vector2d& ground, const Eigen::Vector2d& leader, double track_azimuth) {
  const Eigen::Vector3d d(ground.x() - leader.x(), ground.y() - leader.y(), 0.0);
  return (formation_from_ground(track_azimuth, 0.0) * d).head<2>();
}

Eigen::Vector2d to_ground(const Eigen::Vector2d& formation, const Eigen::Vector2d& leader, double track_azimuth) {
  const Eigen::Vector3d f(formation.x(), formation.y(), 0.0);
  return leader + (ground_from_formation(track_azimuth, 0.0) * f).head<2>();
}

}  // namespace swarm::control
