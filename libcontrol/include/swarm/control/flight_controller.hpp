#pragma once
// PID correction while flying (seed §2.3). The leader FY00 flies its plan and announces its track with
// its emissions; every follower's position in the leader's track frame is tracked by a Kalman filter
// (dead reckoning from its own IMU and the leader's track between fixes, each round's bearing fix
// weighed by its covariance), and its speed (seed eqs. (22)-(23)) and heading (eqs. (24)-(26)) are
// corrected around the slot's rigid-motion feedforward.

#include "swarm/control/formation.hpp"
#include "swarm/control/pid.hpp"

#include <Eigen/Core>

#include <map>
#include <optional>

namespace swarm::control {

struct FlightGains {
  PidGains speed;              // k_pv, k_iv, k_dv
  ErrorWeights speed_error;    // I_x, I_v, E_i
  PidGains heading;            // k_pp, k_ip, k_dp
  ErrorWeights heading_error;  // I_y, I_ρ, H_i
  bool correction = true;      // false: copy the leader's speed and turn rate (the uncorrected baseline)
  // The position filter: how fast dead reckoning drifts (1-σ, m per √s: IMU heading jitter, the
  // leader's extrapolated track), and the least 1-σ error of a fix (its emitters' own errors, the frame
  // rotation from the IMU heading), added to the covariance positioning reports.
  double dead_reckoning_noise_m = 0.1;
  double fix_noise_floor_m = 0.5;
  // Correct only once the filter knows the follower this well (1-σ, m); until then copy the leader.
  // The first fixes are located against emitters believed on their slots, which they are not: acting
  // on them at once makes the formation worse before it makes it better. Once acquired, a follower is
  // corrected until its uncertainty grows past three times this (fixes lost for long), so the filter's
  // breathing between fixes never switches the correction on and off.
  double correct_below_m = 1.0;
};

// What a follower knows about itself and the leader at a control step: its own speed and heading
// (its IMU), and the leader's announced speed, heading and turn rate, all at the same instant.
struct FlightState {
  double own_speed_mps = 0.0;
  double own_heading_rad = 0.0;
  double leader_speed_mps = 0.0;
  double leader_heading_rad = 0.0;
  double leader_turn_rate_rad_s = 0.0;
};

struct FlightCommand {
  double speed_mps = 0.0;
  double yaw_rate_rad_s = 0.0;
};

class FlightController {
 public:
  FlightController(Formation formation, FlightGains gains);

  // Dead reckoning over the step just flown: `state` is read after it (the airframe moved with that
  // speed and heading), so the estimate follows what was flown, not what was commanded.
  void propagate(int id, const FlightState& state, double dt_s);

  // A follower's fix of this round in the formation frame its emitters define, with its covariance.
  // Angles cannot see the formation's rotation about the leader, so with bearings the fix's heading
  // (in that frame) is compared with what the follower knows of its heading relative to the leader's
  // track (own IMU minus the announced track): the difference is that frame's rotation, and the fix is
  // turned back by it. Returns false for a drone that is not a follower.
  bool on_fix(int id, const positioning::Vec2& position, const Eigen::Matrix2d& covariance, std::optional<double> fix_heading_rad,
              std::optional<double> heading_to_track_rad);

  // The command of follower `id` for the step starting now.
  FlightCommand step(int id, const FlightState& state);

  [[nodiscard]] std::optional<positioning::Vec2> estimate(int id) const;
  [[nodiscard]] std::optional<Eigen::Matrix2d> covariance(int id) const;

 private:
  struct Follower {
    std::optional<positioning::Vec2> position;  // track frame, filtered
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    bool acquired = false;  // known well enough once: corrected from then on (see step())
    DiscretePid speed;
    DiscretePid heading;
  };
  Formation formation_;
  FlightGains gains_;
  std::map<int, Follower> followers_;
};

}  // namespace swarm::control
