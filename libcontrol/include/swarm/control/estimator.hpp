#pragma once
// The estimation half of the adjustment scheme: one round of measurements and the controller's
// beliefs in, a fix per drone out. It is what the positioning service runs; AdjustmentController
// runs the same class in-process, so `swarmctl simulate` and the DDS mission estimate identically.
//
//   1. every receiver alone (libpositioning::locate; emitters at their believed positions, own
//      belief as prior; anonymous signals by assignment enumeration, then resolved where every
//      located receiver agrees, and the undecided receivers located again with them known),
//   2. cooperatively: all receivers and untrusted emitters jointly over a window of rounds
//      (positioning::solve_network), each past round offset by the odometry flown since, and every
//      round that left the window kept as an information prior (a sliding-window smoother with
//      marginalisation): the fix uses every measurement of the mission, relinearising the recent
//      ones, so it approaches the multi-round Cramér-Rao bound instead of a three-round one.

#include "swarm/control/belief.hpp"
#include "swarm/control/formation.hpp"
#include "swarm/control/information.hpp"
#include "swarm/control/measurements.hpp"
#include "swarm/positioning/integrity.hpp"
#include "swarm/positioning/locate.hpp"

#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace swarm::control {

struct AdjustmentConfig;

struct DroneEstimate {
  int drone = 0;
  positioning::Vec2 position = positioning::Vec2::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double slot_error_m = 0.0;  // |slot - estimate|, the controller's own view
  // Integrity (positioning/integrity.hpp): the horizontal protection level at the configured risk and
  // what it means for acting on the estimate.
  double protection_level_m = std::numeric_limits<double>::infinity();
  positioning::IntegrityState integrity = positioning::IntegrityState::ok;
};

struct DroneFix {
  DroneEstimate estimate;
  bool confirmed = true;  // counts towards convergence
  bool cooperative = false;
  // The drone's own fix (when it was a receiver and could be located).
  positioning::Method method = positioning::Method::ml;
  std::optional<double> heading_rad;
  double residual_rad = 0.0;
  positioning::Assignment assignment;  // anonymous signal → emitter number
};

struct RoundEstimates {
  int round = 0;
  std::vector<DroneFix> fixes;            // drone order
  std::map<int, std::string> unlocated;   // receiver → why its own fix failed
  std::map<std::string, int> rejected;    // error code → count (own fixes and the joint solve)
  std::map<int, int> outliers;            // receiver → its measurements gated out as gross errors this round
  std::set<int> alerts;                   // receivers whose own measurements failed their parity test, not excluded
  bool cooperative = false;               // the joint solve was used
};

// How far from its belief a fix of this drone may plausibly be: the prior disc for its own fix, and
// the controller's outlier gate for every estimate.
double plausible_radius(const Formation& formation, const DroneBelief& belief);

class SwarmEstimator {
 public:
  SwarmEstimator(Formation formation, const AdjustmentConfig& config);

  // `beliefs` must hold every drone the round names; receivers without a belief are rejected as
  // unknown_emitter. Drones missing from `round.odometry` are assumed not to have moved.
  RoundEstimates estimate(const RoundMeasurements& round, const SwarmBelief& beliefs);

  // A round estimated before (by an earlier instance of the service) taken into the window without
  // solving, so that a restarted positioning continues with the window it had. Entries naming
  // anonymous signals are left out (their resolution was the earlier instance's). No-op when the
  // estimation is individual; rounds at or before the window's newest are ignored. Only the window
  // is rebuilt: rounds older than it are not folded into the history (no solution to linearise them
  // at), so a restarted positioning fixes from its window until new rounds leave it. With drift the
  // window is one round, so a restarted positioning starts its filter again from the next round.
  void remember(const RoundMeasurements& round);
  [[nodiscard]] std::size_t window_size() const { return window_.size(); }
  // `drone`'s odometry started again (its agent restarted without its state): its positions in the
  // window's earlier rounds can no longer be offset to now, so those rounds' observations that
  // involve it are left out from here on.
  void forget_odometry(int drone);

 private:
  struct WindowRound {
    int round = 0;
    std::vector<int> emitters;
    std::vector<ReceiverMeasurement> receivers;  // known emitters only
    std::map<int, positioning::Vec2> odometry;
  };
  // The receiver's own fix, or the error code.
  std::variant<DroneFix, std::string> locate_one(const ReceiverMeasurement& m, const std::vector<positioning::Emitter>& emitters,
                                                 const SwarmBelief& beliefs, const std::vector<positioning::Emitter>& candidates) const;
  DroneEstimate make_estimate(int drone, const positioning::Vec2& position, const Eigen::Matrix2d& covariance) const;
  // A receiver's own angles screened for gross errors by their parity (pair angles; positioning/
  // parity.hpp), the excluded ones counted in `out`.
  ReceiverMeasurement screened(const ReceiverMeasurement& m, const SwarmBelief& beliefs, RoundEstimates& out) const;
  // A one-receiver fix's protection level: its measurements and its emitters' believed positions
  // (their covariance as prior rows: a belief can be wrong too) as one linear model, and that model's
  // residual test: failed, the fix is an alert (a fault detected that one fix cannot exclude).
  void protect_own(DroneFix& fix, const ReceiverMeasurement& m, const SwarmBelief& beliefs) const;
  void protect(DroneEstimate& e, const positioning::FaultSensitivity& s) const;
  // Each estimate of a round solved alone, information-weighted with the drone's belief where the
  // two agree (χ²(2) at 0.999).
  void fuse_with_beliefs(RoundEstimates& out, const SwarmBelief& beliefs) const;
  // Solves the window, excluding up to `max_gated` gross errors; false (and why in `failure`) when no
  // start gives a solution consistent within noise.
  bool solve_window(const SwarmBelief& beliefs, const std::map<int, DroneFix>& fixes, const std::vector<ReceiverMeasurement>& receivers,
                    RoundEstimates& out, std::size_t max_gated, std::string& failure);

  Formation formation_;
  positioning::MeasurementModel model_;
  double sigma_rad_;
  double tolerance_m_;
  bool cooperative_;
  int window_rounds_;
  bool keep_history_;
  double drift_m_;     // σ per axis per round period of each drone's unobserved drift
  positioning::IntegrityParams integrity_;
  bool noise_free_;  // the sensor's σ is 0: protection levels are reported, not acted on
  int last_round_ = 0;  // the last round estimated (the drift since grows the history)
  std::deque<WindowRound> window_;
  InformationHistory history_;  // the rounds that left the window
};

}  // namespace swarm::control
