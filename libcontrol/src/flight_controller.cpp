#include "swarm/control/flight_controller.hpp"

#include "swarm/positioning/geometry.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace swarm::control {

FlightController::FlightController(Formation formation, FlightGains gains) : formation_(std::move(formation)), gains_(gains) {
  for (const Slot& s : formation_.slots())
    if (s.id != formation_.origin_id()) followers_.emplace(s.id, Follower{std::nullopt, DiscretePid(gains.speed), DiscretePid(gains.heading)});
}

bool FlightController::on_fix(int id, const positioning::Vec2& position, std::optional<double> fix_heading_rad,
                              std::optional<double> heading_to_track_rad) {
  const auto it = followers_.find(id);
  if (it == followers_.end()) return false;
  positioning::Vec2 p = position;
  if (fix_heading_rad && heading_to_track_rad) {
    const double rotation = positioning::wrap_angle(*fix_heading_rad - *heading_to_track_rad);
    p = Eigen::Rotation2Dd(-rotation) * p;  // about the leader, the frame's origin
  }
  it->second.position = p;
  return true;
}

FlightCommand FlightController::step(int id, const FlightState& s, double dt_s) {
  Follower& f = followers_.at(id);
  if (!gains_.correction || !f.position) return {s.leader_speed_mps, s.leader_turn_rate_rad_s};
  const double omega = s.leader_turn_rate_rad_s;
  const positioning::Vec2 slot = *formation_.slot(id);
  // The slot's own motion while the formation turns as a rigid body about the leader: ground velocity
  // v_l x̂ + ω ẑ × slot, in the track frame. It is the feedforward the PID corrects around (the seed's
  // offsets E_i and H_i for a turning formation).
  const positioning::Vec2 v_slot(s.leader_speed_mps - omega * slot.y(), omega * slot.x());
  const double speed_ff = v_slot.norm();
  const double heading_ff = std::atan2(v_slot.y(), v_slot.x());  // relative to the track
  // The follower's velocity relative to the rotating formation frame.
  const double psi = positioning::wrap_angle(s.own_heading_rad - s.leader_heading_rad);
  const positioning::Vec2 p = *f.position;
  const positioning::Vec2 v_frame = s.own_speed_mps * positioning::Vec2(std::cos(psi), std::sin(psi)) -
                                    positioning::Vec2(s.leader_speed_mps, 0.0) + omega * positioning::Vec2(p.y(), -p.x());
  f.position = p + dt_s * v_frame;  // dead reckoning between fixes
  const positioning::Vec2 error = slot - *f.position;
  // Seed eqs. (22)-(23): speed on the along-track error and the relative speed (zero on the slot).
  const double e = weighted_error(gains_.speed_error, error.x(), -v_frame.x());
  // Seed eqs. (24)-(26): heading on the cross-track error and Δρ, the heading difference to what the
  // slot needs (the leader's heading on a straight leg).
  const double e_heading = weighted_error(gains_.heading_error, error.y(), positioning::wrap_angle(heading_ff - psi));
  return {speed_ff + f.speed.update(e), omega + f.heading.update(e_heading)};
}

std::optional<positioning::Vec2> FlightController::estimate(int id) const {
  const auto it = followers_.find(id);
  return it == followers_.end() ? std::nullopt : it->second.position;
}

}  // namespace swarm::control
