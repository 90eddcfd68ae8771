#pragma once
// Electromagnetic silence: which drones emit this round. The origin drone (FY00) always emits, plus
// at most K others. Policies see beliefs only.

#include "swarm/control/belief.hpp"
#include "swarm/control/formation.hpp"
#include "swarm/control/information.hpp"
#include "swarm/control/worker_pool.hpp"
#include "swarm/positioning/measurement.hpp"

#include <map>
#include <memory>
#include <optional>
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

// Picks the set whose believed geometry gives the receivers the smallest predicted error (sum of the
// CRLB's mean square over the receivers) plus the emitters' own belief uncertainty, so that the
// best-established drones emit. With history, the predicted error is the bound after this round given
// every earlier schedule's information (kept at the beliefs of its round), so the set that covers what
// the history leaves weakest wins, not the one that is best for a single round again and again. A small penalty on past emissions rotates the duty; with individual
// estimation an emitter is not corrected in its round, so emitting twice running is penalised.
// Exhaustive over the K-subsets when there are at most `exhaustive_limit` of them, otherwise the
// best pair exhaustively and the rest greedily.
class CrlbGreedyPolicy final : public EmitterPolicy {
 public:
  CrlbGreedyPolicy(const Formation& formation, PolicyConfig config, std::size_t exhaustive_limit = 2000);
  std::vector<int> select(int round, const SwarmBelief& belief) override;
  [[nodiscard]] const char* name() const override { return "crlb-greedy"; }

  // The score of one emitter set (lower is better); public for tests and benchmarks.
  [[nodiscard]] double score(const std::vector<int>& emitters, const SwarmBelief& belief, int round) const;

 private:
  [[nodiscard]] bool use_history(const SwarmBelief& belief) const;
  // The predicted error after one more round (`net`, nodes named by `node`) given the history on
  // this round's sample.
  [[nodiscard]] double history_score(const positioning::NetworkProblem& net, const std::map<int, int>& node) const;
  [[nodiscard]] std::vector<int> choose(int round, const SwarmBelief& belief) const;
  // score() of every set, on up to config_.threads threads.
  [[nodiscard]] std::vector<double> score_all(const std::vector<std::vector<int>>& sets, const SwarmBelief& belief, int round) const;
  // The trusted drones plus an evenly spread, round-rotated sample of the others (the origin apart).
  [[nodiscard]] std::vector<int> candidates(int round, const SwarmBelief& belief) const;
  // The joint problem of one round of `emitters` heard by `listeners`, at the beliefs.
  positioning::NetworkProblem round_problem(const std::vector<int>& emitters, const std::vector<int>& listeners, const SwarmBelief& belief,
                                            std::map<int, int>& node) const;

  const Formation& formation_;
  PolicyConfig config_;
  std::size_t exhaustive_limit_;
  InformationHistory predicted_;  // Λ of the rounds scheduled so far (history mode)
  int last_round_ = 0;            // the round predicted_ was last given (drift since grows it)
  struct Sample {
    std::map<int, int> node;  // drone → node
    positioning::InformationPrior prior;
  };
  std::optional<Sample> sample_;  // history mode: this round's scoring sample (every drone of a small swarm)
  // The threads score_all() shares the work with, started on its first parallel stage and kept.
  // Mutable: score_all() is const but runs only inside select(), so never twice at once.
  mutable std::unique_ptr<WorkerPool> scoring_threads_;
};

// A fixed rotation through the non-origin drones in id order, K at a time.
class FixedSchedulePolicy final : public EmitterPolicy {
 public:
  FixedSchedulePolicy(const Formation& formation, int max_emitters);
  std::vector<int> select(int round, const SwarmBelief& belief) override;
  [[nodiscard]] const char* name() const override { return "fixed-schedule"; }

 private:
  int origin_;
  std::vector<int> others_;
  int k_;
};

}  // namespace swarm::control
