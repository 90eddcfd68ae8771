#pragma once
// The emitter policy "crlb-greedy" (the default): the emitters whose believed geometry predicts the
// smallest receiver error.

#include "swarm/control/emitter_policy.hpp"
#include "swarm/control/information.hpp"
#include "swarm/control/worker_pool.hpp"

namespace swarm::control {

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

}  // namespace swarm::control
