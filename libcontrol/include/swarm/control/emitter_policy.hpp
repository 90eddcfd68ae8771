#pragma once
// Electromagnetic silence: which drones emit this round. The origin drone (FY00) always emits, plus
// at most K others. Policies see beliefs only.
//
// Each policy is one file under policies/ and one entry of the registry (emitter_policies.cpp);
// scenarios name it (emitter_policy.name), and so does `swarmctl simulate --policy`.

#include "swarm/control/belief.hpp"
#include "swarm/control/formation.hpp"
#include "swarm/positioning/measurement.hpp"

#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::control {

class EmitterPolicy {
 public:
  virtual ~EmitterPolicy() = default;
  // The round's emitters, origin drone first.
  virtual std::vector<int> select(int round, const SwarmBelief& belief) = 0;
  [[nodiscard]] virtual const char* name() const = 0;
};

struct PolicyConfig {
  int max_emitters = 3;  // besides the origin drone
  positioning::MeasurementModel model = positioning::MeasurementModel::pair_angles;
  double sigma_rad = 1.7453292519943295e-3;
  bool emitters_are_estimated = true;  // cooperative estimation locates the emitters too
  // Large swarms: candidates are the trusted drones plus an evenly spread sample of this many, and a
  // set is scored on an evenly spread sample of this many receivers.
  std::size_t candidate_limit = 24;
  std::size_t receiver_sample = 32;
  // The candidate sample rotates with the round (every drone takes its turn), or stays the same
  // beacons (the estimator's cost then stays bounded over a mission: scenario.proto).
  bool rotate_candidates = false;
  // The estimator keeps every round (cooperative with history): score a set by what it adds to the
  // information the earlier schedules gave. Up to history_limit drones every drone is scored; above,
  // a sample (candidates plus receiver_sample others) with the history marginalised onto it; above
  // history_dense_limit (a dense 2N×2N marginalisation a round), by the beliefs' covariances.
  bool history = false;
  double drift_m = 0.0;  // σ per axis of each drone's drift per round period (the history's process noise)
  std::size_t history_limit = 32;
  std::size_t history_dense_limit = 400;
  // Threads the candidate sets are scored on (0: one per core). The sets are independent and the
  // choice is the same on any number: scored in parallel, compared in order.
  unsigned threads = 0;
};

// A registered policy: the name scenarios give it, what it does, and whether it can plan a flying
// mission's rounds (beliefs that move between rounds, drones lost and back mid-flight).
struct PolicyRegistration {
  std::string_view name;
  std::string_view summary;
  bool flies = false;
  std::unique_ptr<EmitterPolicy> (*make)(const Formation& formation, const PolicyConfig& config) = nullptr;
};

// Every registered policy, in the order `swarmctl` lists them.
std::span<const PolicyRegistration> emitter_policies();
// nullptr when no policy has that name.
const PolicyRegistration* find_emitter_policy(std::string_view name);
// "crlb-greedy, fixed-schedule": the names, for messages and --help.
std::string emitter_policy_names();
// The named policy; std::invalid_argument naming the registered ones when there is none.
std::unique_ptr<EmitterPolicy> make_emitter_policy(std::string_view name, const Formation& formation, const PolicyConfig& config);

}  // namespace swarm::control
