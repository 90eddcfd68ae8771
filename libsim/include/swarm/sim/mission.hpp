#pragma once
// Runs a scenario offline: the simulator holds the truth, the controller sees only measurements.
//
//   each round:  controller.schedule()  →  sensor.measure() from truth  →  controller.update()
//                →  bodies execute the commands  →  scoring against truth
//
// Static scenarios (no flight plan) run the adjustment scheme; flying scenarios run the PID mission
// (flight.hpp).

#include "swarm/control/formation.hpp"
#include "swarm/positioning/integrity.hpp"
#include "swarm/scenario/scenario.pb.h"
#include "swarm/sim/body.hpp"
#include "swarm/sim/scoring.hpp"
#include "swarm/sim/sensor.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace swarm::sim {

struct MissionOverrides {
  std::optional<std::uint64_t> seed;
  std::optional<double> sigma_deg;     // bearing noise
  std::optional<bool> individual;      // estimation mode
  std::optional<std::string> policy;  // a registered emitter policy
  std::optional<int> max_rounds;       // the scenario's stop.max_rounds
  std::optional<double> outlier_fraction;  // the scenario's simulation.disturbance.outlier_fraction
  std::optional<double> outlier_deg;       // and simulation.disturbance.outlier_deg
  std::optional<double> quiet_below_m;     // the scenario's emitter_policy.quiet_below_m
};

// One estimate of a round scored against the truth where its measurements were taken (here, outside
// the firewall): the Stanford diagram's point (protection level, error) and what the estimate said
// of itself.
struct IntegritySample {
  int drone = 0;
  double error_m = 0.0;
  double protection_level_m = 0.0;
  positioning::IntegrityState state = positioning::IntegrityState::ok;
  [[nodiscard]] bool misleading() const { return state == positioning::IntegrityState::ok && error_m > protection_level_m; }
};

struct RoundRecord {
  int round = 0;  // 0: the initial state
  std::vector<int> emitters;
  FormationScore score;
  int emissions_total = 0;
  double max_estimated_error_m = 0.0;  // the controller's own view
  int rejected = 0;                    // receivers that could not be located this round
  std::map<std::string, int> rejected_by_code;
  bool cooperative = false;
  int outliers = 0;                          // measurements the estimator gated out as gross errors
  std::map<int, double> fix_sigma_m;         // per drone fixed this round: sqrt(trace) of its fix's covariance
  std::map<int, Eigen::Vector2d> positions;  // true, formation frame, after the round's moves
  std::map<int, Eigen::Vector2d> measured_at;  // true, when the round's bearings were taken (empty: a silent period)
  std::vector<IntegritySample> integrity;      // every estimate of the round
  std::vector<int> reacquired;
};

struct MissionResult {
  std::string scenario;
  control::Formation formation = control::Formation::circle(1, 3);
  std::vector<RoundRecord> rounds;  // rounds[0] is the initial state
  bool converged = false;
  int rounds_used = 0;
  int emissions_total = 0;
  double final_crlb_max_m = 0.0;  // max over receivers of one round's CRLB at the final geometry
  double predicted_max_m = 0.0;   // the controller's own view at the end: max over drones of its fix's 1-σ radius
  std::string policy;
  std::string estimation;
  int snapshots_per_round = 1;  // measurements per emission (reported when more than one)
};

// The scenario's sensor: its measurement model, bearing noise (σ overridable) and attitude jitter.
SensorModel sensor_model(const scenario::Scenario& s, const MissionOverrides& overrides = {});
KinematicLimits kinematic_limits(const scenario::Mission& m);

// One emission: every drone not in `emitters` measures them from the truth.
control::RoundMeasurements measure_round(int round, std::vector<int> emitters, const std::map<int, Body>& bodies,
                                         const BearingSensor& sensor, std::mt19937_64& rng);
// The same with each drone's own noise stream (sensor_stream), as each drone process has: the offline
// mission then measures exactly what the DDS drones measure.
control::RoundMeasurements measure_round(int round, std::vector<int> emitters, const std::map<int, Body>& bodies,
                                         const BearingSensor& sensor, std::map<int, std::mt19937_64>& streams);

// Seeded initial positions (Table 1 style explicit ones, plus random deviations): the truth.
std::map<int, Eigen::Vector2d> initial_positions(const scenario::Scenario& s, const control::Formation& f, std::uint64_t seed);

MissionResult run_adjustment_mission(const scenario::Scenario& s, const MissionOverrides& overrides = {});

}  // namespace swarm::sim
