#pragma once
// Frame conversions of seed §2.3.
//   eq. (18): body ← formation, R_b = R_φ R_θ R_ψ for roll φ, pitch θ, yaw ψ (the aerospace DCM).
//   eq. (19): formation ← ground, for the leader's track azimuth φ and track tilt μ.
// All are rotations: the inverse conversion is the transpose.

#include <Eigen/Core>

namespace swarm::control {

Eigen::Matrix3d body_from_formation(double roll, double pitch, double yaw);      // seed eq. (18)
Eigen::Matrix3d formation_from_ground(double track_azimuth, double track_tilt);  // seed eq. (19)

inline Eigen::Matrix3d formation_from_body(double roll, double pitch, double yaw) {
  return body_from_formation(roll, pitch, yaw).transpose();
}
inline Eigen::Matrix3d ground_from_formation(double track_azimuth, double track_tilt) {
  return formation_from_ground(track_azimuth, track_tilt).transpose();
}

// Planar helpers for the formation frame of a leader at `leader` (ground) flying along `track_azimuth`.
Eigen::Vector2d to_formation(const Eigen::Vector2d& ground, const Eigen::Vector2d& leader, double track_azimuth);
Eigen::Vector2d to_ground(const Eigen::Vector2d& formation, const Eigen::Vector2d& leader, double track_azimuth);

}  // namespace swarm::control
