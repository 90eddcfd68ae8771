#include "swarm/control/flight_controller.hpp"

#include "swarm/positioning/geometry.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>

namespace swarm::control {
namespace {

using positioning::Vec2;

// The follower's velocity relative to the rotating track frame, at position p.
Vec2 frame_velocity(const FlightState& s, const Vec2& p) {
  const double psi = positioning::wrap_angle(s.own_heading_rad - s.leader_heading_rad);
  return s.own_speed_mps * Vec2(std::cos(psi), std::sin(psi)) - Vec2(s.leader_speed_mps, 0.0) +
         s.leader_turn_rate_rad_s * Vec2(p.y(), -p.x());
}

}  // namespace

FlightController::FlightController(Formation formation, FlightGains gains) : formation_(std::move(formation)), gains_(gains) {
  for (const Slot& s : formation_.slots())
    if (s.id != formation_.origin_id())
      followers_.emplace(s.id, Follower{std::nullopt, Eigen::Matrix2d::Zero(), false, DiscretePid(gains.speed), DiscretePid(gains.heading)});
}

void FlightController::propagate(int id, const FlightState& s, double dt_s) {
  const auto it = followers_.find(id);
  if (it == followers_.end() || !it->second.position) return;
  Follower& f = it->second;
  *f.position += dt_s * frame_velocity(s, *f.position);
  const double q = gains_.dead_reckoning_noise_m;
  f.covariance += Eigen::Matrix2d::Identity() * q * q * dt_s;
}

bool FlightController::on_fix(int id, const Vec2& position, const Eigen::Matrix2d& covariance, std::optional<double> fix_heading_rad,
                              std::optional<double> heading_to_track_rad) {
  const auto it = followers_.find(id);
  if (it == followers_.end()) return false;
  Follower& f = it->second;
  Vec2 z = position;
  Eigen::Matrix2d r = covariance;
  if (fix_heading_rad && heading_to_track_rad) {
    const Eigen::Rotation2Dd back(-positioning::wrap_angle(*fix_heading_rad - *heading_to_track_rad));
    z = back * z;  // about the leader, the frame's origin
    r = back.toRotationMatrix() * r * back.toRotationMatrix().transpose();
  }
  const double floor = gains_.fix_noise_floor_m;
  r += Eigen::Matrix2d::Identity() * floor * floor;
  if (!f.position) {
    f.position = z;
    f.covariance = r;
    return true;
  }
  // Kalman update: the fix weighed against the dead-reckoned estimate by their covariances. (Both
  // exact, as with a zero noise floor and no drift, the sum is singular: take the fix.)
  const Eigen::Matrix2d s = f.covariance + r;
  if (!(std::abs(s.determinant()) > 1e-24)) {
    f.position = z;
    f.covariance = r;
    return true;
  }
  const Eigen::Matrix2d k = f.covariance * s.inverse();
  *f.position += k * (z - *f.position);
  f.covariance = (Eigen::Matrix2d::Identity() - k) * f.covariance;
  return true;
}

FlightCommand FlightController::step(int id, const FlightState& s) {
  Follower& f = followers_.at(id);
  if (f.position) {
    const double sigma = std::sqrt(f.covariance.trace());
    if (sigma <= gains_.correct_below_m) f.acquired = true;
    else if (sigma > 3.0 * gains_.correct_below_m) f.acquired = false;
  }
  if (!gains_.correction || !f.position || !f.acquired) return {s.leader_speed_mps, s.leader_turn_rate_rad_s};
  const double omega = s.leader_turn_rate_rad_s;
  const Vec2 slot = *formation_.slot(id);
  // The slot's own motion while the formation turns as a rigid body about the leader: ground velocity
  // v_l x̂ + ω ẑ × slot, in the track frame. It is the feedforward the PID corrects around (the seed's
  // offsets E_i and H_i for a turning formation).
  const Vec2 v_slot(s.leader_speed_mps - omega * slot.y(), omega * slot.x());
  const double speed_ff = v_slot.norm();
  const double heading_ff = std::atan2(v_slot.y(), v_slot.x());  // relative to the track
  const double psi = positioning::wrap_angle(s.own_heading_rad - s.leader_heading_rad);
  const Vec2 v_frame = frame_velocity(s, *f.position);
  const Vec2 error = slot - *f.position;
  // Seed eqs. (22)-(23): speed on the along-track error and the relative speed (zero on the slot).
  const double e = weighted_error(gains_.speed_error, error.x(), -v_frame.x());
  // Seed eqs. (24)-(26): heading on the cross-track error and Δρ, the heading difference to what the
  // slot needs (the leader's heading on a straight leg).
  const double e_heading = weighted_error(gains_.heading_error, error.y(), positioning::wrap_angle(heading_ff - psi));
  return {speed_ff + f.speed.update(e), omega + f.heading.update(e_heading)};
}

std::optional<Vec2> FlightController::estimate(int id) const {
  const auto it = followers_.find(id);
  return it == followers_.end() ? std::nullopt : it->second.position;
}

std::optional<Eigen::Matrix2d> FlightController::covariance(int id) const {
  const auto it = followers_.find(id);
  if (it == followers_.end() || !it->second.position) return std::nullopt;
  return it->second.covariance;
}

}  // namespace swarm::control
