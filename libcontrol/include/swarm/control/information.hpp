#pragma once
// What past rounds say about the drones, once they are no longer solved for: their linearised cost in
// information form over drone ids, xᵀΛx − 2ηᵀx + c (rad², positions now), with Λ in 2×2 blocks.
//
// The estimator keeps one (rounds leaving its window: a sliding-window smoother with marginalisation)
// and the emitter policy keeps one of what its schedules will have given the estimator (Λ only), so a
// candidate set is scored by what it adds to the history rather than by one round at the beliefs.

#include "swarm/control/belief.hpp"
#include "swarm/positioning/network.hpp"

#include <Eigen/Core>
#include <map>
#include <utility>
#include <vector>

namespace swarm::control {

class InformationHistory {
 public:
  [[nodiscard]] bool empty() const { return info_.empty(); }
  [[nodiscard]] bool holds(int drone) const { return info_.count({drone, drone}) > 0; }
  [[nodiscard]] std::vector<int> drones() const;

  // Folds in one round's linearisation (positioning::linearize_network over nodes `ids`), expressed at
  // the drones' odometry `at`.
  void add(const positioning::InformationPrior& round, const std::vector<int>& ids, const std::map<int, positioning::Vec2>& at = {});

  // Moves the prior to new odometry: a drone now is where it was plus what it flew since (d), so
  // η' = η + Λd and c' = c + dᵀΛd + 2ηᵀd. Drones without odometry in `now` are marginalised out.
  void carry(const std::map<int, positioning::Vec2>& now);

  // Every drone held has moved by an unobserved random displacement of covariance variance_m2·I since
  // (drift: wind, odometry error), independent per drone: the prior's covariance grows by that on each
  // drone's block, its mean stays. In information form, per drone k (cost units rad², so the noise
  // weighs s = σ²/variance): the old position is marginalised out of the cost plus s·|x'_k − x_k|²,
  // A = Λ_kk + sI: Λ_ij −= Λ_ik A⁻¹ Λ_kj, Λ_ik' = s Λ_ik A⁻¹, Λ_k'k' = sI − s²A⁻¹,
  // η_i −= Λ_ik A⁻¹ η_k, η_k' = s A⁻¹ η_k, c −= η_kᵀ A⁻¹ η_k.
  void add_drift(double variance_m2, double sigma_rad);

  // Schur complement on the drone's block: its old position becomes a nuisance parameter, and what it
  // said about the others (through the rounds they shared) stays as coupling between them.
  void marginalise_out(int drone);
  // Marginalises out every drone no longer believed in, or now a reference (references are exact).
  void retain(const SwarmBelief& beliefs);

  // As the prior of a network problem whose node k is drone ids[k]. Every drone held must have a node.
  [[nodiscard]] positioning::InformationPrior to_prior(const std::map<int, int>& node, std::size_t nodes) const;
  // The same restricted to the drones `node` names, every other drone held marginalised out (one dense
  // Schur complement): what the history says about a sample of a large swarm.
  [[nodiscard]] positioning::InformationPrior marginal(const std::map<int, int>& node, std::size_t nodes) const;

  void clear() { *this = {}; }

 private:
  // Λ_ik for every neighbour i of drone k (a copy: the callers rewrite those blocks).
  [[nodiscard]] std::map<int, Eigen::Matrix2d> links_to(int drone) const;

  std::map<std::pair<int, int>, Eigen::Matrix2d> info_;  // both (i, j) and (j, i)
  std::map<int, positioning::Vec2> eta_;
  std::map<int, positioning::Vec2> at_;  // odometry the prior is expressed at
  double constant_ = 0.0;
  int measurements_ = 0, parameters_ = 0;
};

}  // namespace swarm::control
