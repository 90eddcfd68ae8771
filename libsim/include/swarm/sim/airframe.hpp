#pragma once
// The simulated airframe of a flying drone, shared by the offline flight and swarm-drone's simulated
// drone so both draw the same noise: each drone has its own random streams (its sensor's and its
// IMU's), seeded from the scenario's seed and its number, so a drone measures the same in its own
// process as in the offline mission.

#include "swarm/control/flight_mission.hpp"
#include "swarm/scenario/scenario.pb.h"
#include "swarm/sim/body.hpp"

#include <cstdint>
#include <random>

namespace swarm::sim {

std::mt19937_64 sensor_stream(std::uint64_t seed, int drone);
std::mt19937_64 imu_stream(std::uint64_t seed, int drone);

// A hovering drone's drift over round period `period` (noise.drift_m, σ per axis): the displacement
// nothing on board observes. A function of (seed, drone, period) alone, so that the offline mission
// and a drone process (restarted or not, told of the period late or not) draw the same.
Eigen::Vector2d drift_step(double drift_m, std::uint64_t seed, int drone, int period);

// What the drone's IMU reports: its speed, and its heading with the yaw jitter (σ in rad).
control::ImuState read_imu(const Body& body, double yaw_jitter_rad, std::mt19937_64& rng);

// How the leader flies its plan: it eases into speed and turn-rate changes so its followers, whose
// slots may need more than it does (an outer slot of a turn), can keep up.
struct LeaderLimits {
  double accel_mps2 = 0.0;         // speed change per second (at most the airframe's)
  double turn_accel_rad_s2 = 0.0;  // turn-rate change per second; 0: at once
};
LeaderLimits leader_limits(const scenario::Mission& m);

// What the leader announces with its emission at `step`: its IMU, its turn rate, and the plan's leg.
control::LeaderTrack leader_track(int step, const Body& leader, const control::ImuState& imu, const control::LegSpan& leg,
                                  const LeaderLimits& limits);

// One step of the leader along its plan.
void fly_leader(Body& leader, const control::LegSpan& leg, double dt_s, const KinematicLimits& limits, const LeaderLimits& leader_limits);

// The leg of the plan that `step` belongs to (the last one after the end).
const control::LegSpan& leg_at(const std::vector<control::LegSpan>& legs, int step);

}  // namespace swarm::sim
