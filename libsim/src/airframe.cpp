#include "swarm/sim/airframe.hpp"

#include <algorithm>
#include <numbers>

namespace swarm::sim {
namespace {

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

}  // namespace

std::mt19937_64 sensor_stream(std::uint64_t seed, int drone) { return std::mt19937_64(seed ^ (kGolden * static_cast<std::uint64_t>(drone + 1))); }

std::mt19937_64 imu_stream(std::uint64_t seed, int drone) {
  return std::mt19937_64((seed ^ 0x1a2b3c4d5e6f7081ULL) ^ (kGolden * static_cast<std::uint64_t>(drone + 1)));
}

Eigen::Vector2d drift_step(double drift_m, std::uint64_t seed, int drone, int period) {
  std::mt19937_64 rng((seed ^ 0x7f4a7c15d1b54a32ULL) ^ (kGolden * static_cast<std::uint64_t>(drone + 1)) ^
                      (0xd1b54a32d192ed03ULL * static_cast<std::uint64_t>(period)));
  std::normal_distribution<double> unit(0.0, 1.0);
  const double x = unit(rng);
  return drift_m * Eigen::Vector2d(x, unit(rng));
}

control::ImuState read_imu(const Body& body, double yaw_jitter_rad, std::mt19937_64& rng) {
  std::normal_distribution<double> unit(0.0, 1.0);
  const double jitter = yaw_jitter_rad > 0.0 ? yaw_jitter_rad * unit(rng) : 0.0;
  return {body.speed_mps, body.attitude.z() + jitter};
}

control::LeaderTrack leader_track(int step, const Body& leader, const control::ImuState& imu, const control::LegSpan& leg,
                                  const LeaderLimits& limits) {
  return {step, imu.speed_mps, leg.speed_mps, limits.accel_mps2, imu.heading_rad, leader.turn_rate_rad_s, leg.turn_rate_rad_s,
          limits.turn_accel_rad_s2};
}

LeaderLimits leader_limits(const scenario::Mission& m) {
  const auto& p = m.flight_plan();
  LeaderLimits l;
  l.accel_mps2 = p.leader_accel_mps2() > 0 ? std::min(p.leader_accel_mps2(), m.kinematics().max_accel_mps2()) : m.kinematics().max_accel_mps2();
  l.turn_accel_rad_s2 = p.leader_turn_accel_deg_s2() * std::numbers::pi / 180.0;
  return l;
}

void fly_leader(Body& leader, const control::LegSpan& leg, double dt_s, const KinematicLimits& limits, const LeaderLimits& leader_limits) {
  KinematicLimits l = limits;
  l.max_accel_mps2 = leader_limits.accel_mps2;
  fly(leader, leg.speed_mps, leg.turn_rate_rad_s, dt_s, l, leader_limits.turn_accel_rad_s2);
}

const control::LegSpan& leg_at(const std::vector<control::LegSpan>& legs, int step) {
  for (const control::LegSpan& l : legs)
    if (step < l.first_step + l.steps) return l;
  return legs.back();
}

}  // namespace swarm::sim
