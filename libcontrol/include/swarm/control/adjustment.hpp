#pragma once
// The adjustment scheme (contest tasks 3 and 4): each round the scheduled drones emit, every other
// drone measures, the drones are located from those measurements alone, and each is commanded towards
// its slot. The trusted references (FY00, FY01) fix the rotation and scale the angles cannot observe,
// so the formation converges onto its true slots, not just onto some similar shape.
//
// Estimation is COOPERATIVE by default: every receiver is first located alone with libpositioning
// (emitters at their believed positions, own slot as prior), then all receivers and the untrusted
// emitters are solved jointly (positioning::solve_network), which removes the emitters' belief errors
// in the same round. INDIVIDUAL keeps the per-receiver fixes only, as the published schemes do.

#include "swarm/control/belief.hpp"
#include "swarm/control/emitter_policy.hpp"
#include "swarm/control/estimator.hpp"
#include "swarm/control/formation.hpp"
#include "swarm/control/measurements.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace swarm::control {

enum class Estimation { cooperative, individual };

struct AdjustmentConfig {
  Estimation estimation = Estimation::cooperative;
  std::string policy = "crlb-greedy";  // a registered emitter policy (emitter_policy.hpp)
  int max_emitters = 3;
  positioning::MeasurementModel model = positioning::MeasurementModel::pair_angles;
  double sigma_rad = 0.0;       // the sensor's noise; 0 = noise-free (full gain always)
  double gain = 1.0;            // fraction of the estimated error commanded while it is above noise
  double tolerance_m = 1e-6;    // converged when every estimated slot error is below
  bool rotate_candidates = false;  // emitter_policy.rotate_candidates (scenario.proto)
  double quiet_below_m = 0.0;   // emission control: also converged once every fix's 1-σ radius is below (0: off)
  std::vector<int> trusted;     // references; empty = origin and axis drones
  double initial_uncertainty_m = 0.0;  // 1-σ belief of an untrusted drone before its first fix
  int window_rounds = 3;        // cooperative: rounds of observations solved together (relinearised)
  // Cooperative: rounds leaving the window stay as an information prior, so every fix uses the whole
  // mission. Needs odometry as exact as the commands (hovering); off in flight (dead reckoning).
  bool keep_history = true;
  // Drift: σ per axis of every untrusted drone's unobserved displacement per round period (the
  // estimator's and the policy's process noise; the beliefs' covariances grow by it).
  double drift_m = 0.0;
  // Station keeping: once converged, this many more round periods, silent while every drone's
  // predicted error stays below quiet_below_m (Mission).
  int keep_station_rounds = 0;
  // Integrity: the risk every estimate's protection level is computed at, the alert limit above which
  // the formation does not move a drone on it, and the sensor's fault model (outlier rate per
  // measurement). alert_limit_m 0: no limit (scenario files resolve theirs against the spacing,
  // control::integrity_params).
  positioning::IntegrityParams integrity;
};

// What the configuration tells its emitter policy: the set size, the sensor, and whether the
// estimator keeps every round (the policy then scores a set by what it adds to that history).
PolicyConfig policy_config(const AdjustmentConfig& config);

struct RoundOutcome {
  std::vector<DroneEstimate> estimates;
  std::vector<MotionCommand> commands;
  std::map<std::string, int> rejected;  // error code → receivers that could not be located
  bool cooperative = false;             // the joint solve was used this round
  int outliers = 0;                     // measurements gated out as gross errors this round
  // Integrity of the round's estimates: how many there were, how many were not acted on because their
  // protection level exceeded the alert limit (unavailable) or a fault was detected and not excluded
  // (alert), and the drones re-acquired (a belief contradicted by consistent fixes, re-initialised).
  std::vector<DroneEstimate> assessed;  // every estimate of the round, acted on or not
  int unavailable = 0;
  int alerts = 0;
  std::vector<int> reacquired;
  double max_estimated_error_m = 0.0;
  bool converged = false;
};

class AdjustmentController {
 public:
  AdjustmentController(Formation formation, AdjustmentConfig config);

  // The emitters of `round` (origin drone first). Rounds count from 1.
  std::vector<int> schedule(int round);

  // Locates the receivers (and, cooperatively, the emitters) and commands every drone towards its slot:
  // estimate() then apply(). Drones the round gives no odometry for are assumed to have flown exactly
  // what they were commanded.
  RoundOutcome update(const RoundMeasurements& round);

  // The command half alone, for estimates made elsewhere (the positioning service).
  RoundOutcome apply(const RoundEstimates& estimates);

  // Plans without a drone from now on (lost), or with one more (joined late, believed on its slot).
  void remove_drone(int drone);
  // A planned drone's belief as saved by an earlier instance (Mission::resume).
  void restore_belief(int drone, const DroneBelief& belief);
  void add_drone(int drone);

  [[nodiscard]] const SwarmBelief& belief() const { return belief_; }
  [[nodiscard]] const Formation& formation() const { return formation_; }
  [[nodiscard]] const char* policy_name() const { return policy_->name(); }
  [[nodiscard]] const AdjustmentConfig& config() const { return config_; }
  // Needs no further round: a reference, within tolerance of its slot, or (emission control) fixed
  // with a predicted error below quiet_below_m.
  [[nodiscard]] bool settled(const DroneBelief& b) const;
  // Station keeping: every drone a reference, or fixed with a predicted error below quiet_below_m
  // after `periods` more round periods of drift.
  [[nodiscard]] bool quiet_after(int periods) const;
  // `periods` round periods passed: every untrusted belief's covariance grows by the drift.
  void drift(int periods);

 private:
  double effective_sigma() const;
  // The estimates come from the estimator's whole history (cooperative with keep_history).
  bool filtered() const;
  DroneBelief initial_belief(int drone) const;
  // Records a fix and commands the drone towards its slot. Unconfirmed fixes move the drone but do not
  // count towards convergence.
  void command(int round, const DroneEstimate& estimate, RoundOutcome& out, bool confirmed);

  Formation formation_;
  AdjustmentConfig config_;
  SwarmBelief belief_;
  std::unique_ptr<EmitterPolicy> policy_;
  SwarmEstimator estimator_;
  std::map<int, positioning::Vec2> commanded_total_;  // the odometry a drone that flies exactly would report
};

}  // namespace swarm::control
