#pragma once
// PID correction while flying (seed §2.3). The leader FY00 flies its plan and announces its speed and
// heading with its emissions; every follower locates itself in the formation frame from bearings
// (libpositioning, emitters at their slots), dead-reckons between fixes with its own and the leader's
// velocity, and corrects its speed (seed eqs. (22)-(23)) and heading (eqs. (24)-(26)).

#include "swarm/control/formation.hpp"
#include "swarm/control/pid.hpp"

#include <map>
#include <optional>

namespace swarm::control {

struct FlightGains {
  PidGains speed;          // k_pv, k_iv, k_dv
  ErrorWeights speed_error;    // I_x, I_v, E_i
  PidGains heading;        // k_pp, k_pd (k_i unused, as in the seed)
  ErrorWeights heading_error;  // I_y, I_ρ, H_i
  bool correction = true;  // false: copy the leader's speed and turn rate (the uncorrected baseline)
};

// What a follower knows about itself and the leader at a control step: its own speed and heading
// (its IMU), and the leader's announced speed, heading and turn rate.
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

  // A follower's fix of this round in the formation frame its emitters' slots define. Angles cannot
  // see the formation's rotation about the leader, so with bearings the fix's heading (in that frame)
  // is compared with what the follower knows of its heading relative to the leader's track (own IMU
  // minus the announced track): the difference is that frame's rotation, and the fix is turned back
  // by it. Returns false for a drone that is not a follower.
  bool on_fix(int id, const positioning::Vec2& position, std::optional<double> fix_heading_rad, std::optional<double> heading_to_track_rad);

  // One control step of length dt for follower `id`.
  FlightCommand step(int id, const FlightState& state, double dt_s);

  [[nodiscard]] std::optional<positioning::Vec2> estimate(int id) const;

 private:
  struct Follower {
    std::optional<positioning::Vec2> position;  // formation frame, dead-reckoned between fixes
    DiscretePid speed;
    DiscretePid heading;
  };
  Formation formation_;
  FlightGains gains_;
  std::map<int, Follower> followers_;
};

}  // namespace swarm::control
