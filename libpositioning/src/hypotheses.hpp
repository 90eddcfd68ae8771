#pragma once
// Every position that could explain one emitter set's measurements: closed-form candidates, each
// refined by maximum likelihood, duplicates merged, sorted by cost.

#include "swarm/positioning/locate.hpp"
#include "swarm/positioning/problem.hpp"

#include <Eigen/Core>
#include <vector>

namespace swarm::positioning::detail {

struct Hypothesis {
  Vec2 position = Vec2::Zero();
  double heading_rad = 0.0;
  double sum_squared = 0.0;  // rad²
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  int iterations = 0;
  bool converged = true;
  Method method = Method::closed_form;
};

struct HypothesisSet {
  std::vector<Hypothesis> items;  // sorted by sum_squared
  bool continuum = false;  // a whole arc of positions fits every measurement: the fix is not observable
};

// `gate` is the consistency threshold on Σ (r/σ)². Closed-form candidates costing more than
// options.candidate_gate_factor·gate are not refined: they sit on the wrong arc of an inscribed-angle
// circle, and walking them to the true fix only costs time (and iterations they may not finish).
//
// refine_cheapest: when no candidate passes, still refine the cheapest (one emitter set: the fix must
// come from somewhere). Off when scoring anonymous assignments: an assignment whose every candidate
// misses that badly is scored unrefined, as a clear non-contender, instead of paying for ML walks.
Result<HypothesisSet> solve_hypotheses(const Problem& problem, const LocateOptions& options, double sigma_rad, double gate,
                                       bool refine_cheapest = true);

}  // namespace swarm::positioning::detail
