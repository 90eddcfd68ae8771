#pragma once
// PID correction while flying (seed §2.3). The leader FY00 flies its plan and announces its track with
// its emissions; the followers' positions in the leader's track frame are tracked by one joint Kalman
// filter (dead reckoning from each follower's IMU and the leader's track between fixes; each round's
// bearing fixes in one update that knows how every fix depends on the emitters it was located
// against), and each follower's speed (seed eqs. (22)-(23)) and heading (eqs. (24)-(26)) are
// corrected around the slot's rigid-motion feedforward.

#include "swarm/control/formation.hpp"
#include "swarm/control/pid.hpp"

#include <Eigen/Core>

#include <map>
#include <set>
#include <vector>
#include <optional>

namespace swarm::control {

struct FlightGains {
  PidGains speed;              // k_pv, k_iv, k_dv
  ErrorWeights speed_error;    // I_x, I_v, E_i
  PidGains heading;            // k_pp, k_ip, k_dp
  ErrorWeights heading_error;  // I_y, I_ρ, H_i
  bool correction = true;      // false: copy the leader's speed and turn rate (the uncorrected baseline)
  // The position filter: how fast dead reckoning drifts (1-σ, m per √s: IMU heading jitter, the
  // leader's extrapolated track), and the least 1-σ error of a fix beyond what its emitters' errors
  // explain (those the filter carries itself: linearisation, roll and pitch jitter), added to the
  // covariance positioning reports.
  double dead_reckoning_noise_m = 0.1;
  double fix_noise_floor_m = 0.5;
  // Correct only once the follower has been fixed and the filter knows it this well (1-σ, m); until
  // then copy the leader. Once acquired, a follower is corrected until its uncertainty grows past three
  // times this (fixes lost for long), so the filter's breathing between fixes never switches the
  // correction on and off.
  double correct_below_m = 1.0;
  // Where the filter starts: every follower on its slot within this (1-σ per axis, m), the drones in
  // `start_on_slot` (the trusted references) exactly on theirs. Bearing fixes carry the formation's
  // shape but not its scale (angles are the same for a formation twice as large), so the scale is
  // what this prior, the references and the dead-reckoned motion say, never what a round's solve
  // happened to converge to.
  double slot_prior_m = 1.0;
  // 1-σ of one IMU's heading reading (rad): a follower's own, which a fix's heading is compared with,
  // and the leader's, which its announcement carries.
  double imu_heading_noise_rad = 0.005;
  // How much of each heading reading (a follower's IMU, the leader's announcement) the heading it is
  // steered on takes; the rest is the previous one turned by the yaw rate flown since. 1: as read.
  double heading_smoothing = 1.0;
  std::set<int> start_on_slot;
  // Each fix's innovation test (NIS against the filter's prediction): its false-alarm probability.
  double innovation_false_alarm = 1e-3;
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

  // One follower's fix of a round, located alone against the round's emitters at the positions it
  // was given for them (`emitters`, the leader among them), with its covariance; with bearings, the
  // fix's heading in that frame (`fix_heading_rad`) and what the follower knows of its heading
  // relative to the leader's track (own IMU minus the announced track).
  struct Fix {
    int drone = 0;
    positioning::Vec2 position = positioning::Vec2::Zero();
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();
    std::optional<double> fix_heading_rad;
    std::optional<double> heading_to_track_rad;
    std::vector<std::pair<int, positioning::Vec2>> emitters;
  };
  // The leader announced its track: the track heading in use now takes `weight` of the leader's
  // reading (FlightGains::heading_smoothing; 1 for the first announcement). Its error, common to
  // every follower's heading to the track until the next announcement, is a state of the filter:
  // each round's fix headings measure it, and dead reckoning and steering fly on the corrected one.
  void on_announcement(double weight);
  // A round's fixes, taken together: one joint Kalman update of every follower. A fix located
  // against emitters that are not where they were believed is off by ∂fix/∂emitters times their
  // error (the implicit function of the bearing equations, linearised at the fix): the update has
  // that dependence in its measurement matrix, so a fix moves its emitters' estimates as well as its
  // own, and the emitters' uncertainty widens the fix instead of being mistaken for the receiver's
  // position. With bearings, the fix's heading against the IMU's says how the emitters' frame is
  // turned (a row of its own), which is what pins the formation's rotation. Returns the fixes taken.
  int on_round(const std::vector<Fix>& fixes);
  // The command of follower `id` for the step starting now. The formation is corrected as one: no
  // follower is corrected until every present follower has been fixed and is known to
  // `correct_below_m` (or, should one never be, kRoundsApart rounds after the first fix). Corrected
  // while the rest wait, the few known first, a reference on its slot among them, are steered on
  // their estimates' errors alone, and the formation's error grows before it shrinks.
  FlightCommand step(int id, const FlightState& state);
  static constexpr int kRoundsApart = 3;
  // A lost follower does not hold the others back. One that joins again starts over: its estimate
  // from its slot prior, uncorrelated with the others, corrected once it is fixed and known.
  void drone_lost(int id);
  void drone_joined(int id);

  [[nodiscard]] std::optional<positioning::Vec2> estimate(int id) const;
  // Fixes refused by the innovation test, and followers re-acquired, since the start.
  [[nodiscard]] int refused() const { return refused_; }
  [[nodiscard]] int reacquired() const { return reacquired_; }
  [[nodiscard]] std::optional<Eigen::Matrix2d> covariance(int id) const;

 private:
  struct Follower {
    int index = 0;          // its block in the joint state
    bool fixed = false;     // located at least once
    bool acquired = false;  // known well enough once: corrected from then on (see step())
    bool present = true;
    DiscretePid speed;
    DiscretePid heading;
    int refused = 0;  // its fixes refused by the innovation test in a row
    positioning::Vec2 refused_fix = positioning::Vec2::Zero();       // the last refused fix
    positioning::Vec2 refused_estimate = positioning::Vec2::Zero();  // and the filter's estimate then
    double refused_fix_variance = 0.0;
  };
  [[nodiscard]] positioning::Vec2 position(const Follower& f) const { return x_.segment<2>(2 * f.index); }
  [[nodiscard]] double sigma(const Follower& f) const;  // the radius of its position's 1-σ ellipse
  // Its estimate on its slot, known to sigma_m per axis and uncorrelated with the rest of the state.
  void place_on_slot(int id, const Follower& f, double sigma_m);
  bool formation_acquired();
  // The follower's heading relative to the true track: its IMU's less the track in use, plus that
  // track's estimated error (the track in use minus the true one). Fix::heading_to_track_rad is
  // the uncorrected one, against the track in use.
  [[nodiscard]] double heading_to_true_track(const FlightState& s) const;
  Formation formation_;
  FlightGains gains_;
  std::map<int, Follower> followers_;
  // Every follower's position in the track frame, then the error of the track heading in use (the
  // leader's last announcement flown on), and their joint covariance (the fixes of a round are
  // correlated through the emitters they share and the frame they are solved in).
  int track_error_ = 0;  // the track heading error's index in the state
  bool together_ = false;  // every present follower known: the formation is corrected
  int rounds_apart_ = 0;   // rounds with fixes while it was not
  Eigen::VectorXd x_;
  Eigen::MatrixXd p_;
  int refused_ = 0;
  int reacquired_ = 0;
};

}  // namespace swarm::control
