#pragma once
// Cooperative positioning: one joint maximum-likelihood fix of the whole swarm from the angles of
// several rounds, anchored on the trusted drones (FY00, FY01).
//
// A receiver alone must take the emitters' believed positions as exact, so an emitter 10 m off biases
// every receiver. Jointly, every untrusted emitter is seen by every receiver, so the measurements
// determine it, and the anchors fix the rotation and scale angles cannot observe. One round is not
// always enough: when the untrusted drones all lie on one circle through FY01 around FY00 (a circle
// formation near convergence) the angles leave a two-parameter family of configurations free to
// first order. Observations of earlier rounds, with each drone's position carried forward by the
// displacement it was commanded since, see that family from other emitters and remove it.
//
// Unknowns: the current position of every non-anchored node, plus the heading of each bearing
// observation. Levenberg-Marquardt on the sparse normal equations (Eigen's SimplicialLDLT): each
// observation touches one receiver, its emitters and its heading, so cost grows with the number of
// observations, not with its square.

#include "swarm/positioning/error.hpp"
#include "swarm/positioning/integrity.hpp"
#include "swarm/positioning/ml.hpp"
#include "swarm/positioning/problem.hpp"

#include <Eigen/Core>
#include <vector>

namespace swarm::positioning {

// One receiver's measurements of one round. A node's position at that round is its current position
// plus the offset (minus the displacement it has made since).
struct NetworkObservation {
  int receiver = 0;  // node index
  Vec2 receiver_offset = Vec2::Zero();
  std::vector<int> emitters;  // node indices; IndexedAngle/IndexedBearing indices refer to this list
  std::vector<Vec2> emitter_offsets;
  std::vector<IndexedAngle> angles;
  std::vector<IndexedBearing> bearings;
};

// What earlier rounds, no longer solved for, still say about the nodes: their linearised cost in
// information form, xᵀΛx − 2ηᵀx + c over the node positions (cost units: rad², like the residuals).
// A sliding-window smoother keeps it so that rounds leaving the window keep their information (the
// prior of a marginalised round; see linearize_network).
struct InformationBlock {
  int row = 0, col = 0;  // node indices; both (i, j) and (j, i) are listed, Λ_ji = Λ_ijᵀ
  Eigen::Matrix2d value = Eigen::Matrix2d::Zero();
};

struct InformationPrior {
  std::vector<InformationBlock> blocks;
  std::vector<Vec2> eta;     // per node (empty: zero)
  double constant = 0.0;     // c, so that the cost stays a χ² of every measurement ever used
  int measurements = 0;      // measurements folded in
  int parameters = 0;        // nuisance parameters folded out with them (bearing headings)
  [[nodiscard]] bool empty() const { return blocks.empty(); }
};

struct NetworkProblem {
  MeasurementModel model = MeasurementModel::pair_angles;
  std::vector<Vec2> nodes;     // start positions (now); exact for anchors
  std::vector<bool> anchored;  // per node
  // Optional, per node: covariance of its believed position (= its start), a Gaussian prior. Empty or
  // zero: none. Fuses what earlier fixes knew when the noise is real.
  std::vector<Eigen::Matrix2d> prior_covariance;
  std::vector<NetworkObservation> observations;
  InformationPrior information;  // marginalised rounds; no node it names may be anchored
  double sigma_rad = 1.7453292519943295e-3;
};

struct NetworkSolution {
  std::vector<Vec2> nodes;
  std::vector<Eigen::Matrix2d> covariance;  // σ²(JᵀJ)⁻¹ blocks; zero for anchors
  std::vector<bool> determined;             // false: not observed, or in a direction the data leave free
  std::vector<double> headings;             // per observation (bearings)
  double sum_squared = 0.0;                 // rad² (plus priors)
  int measurements = 0;                     // including the information prior's
  int parameters = 0;                       // including the information prior's nuisance parameters
  int iterations = 0;
  bool converged = false;
  // For fault detection (solve_network only; see network_normalized_residuals): per observation,
  // each measurement's leverage aⱼᵀ(JᵀJ)⁻¹aⱼ, from the covariances' selected inverse.
  std::vector<std::vector<double>> leverage;
};

Result<NetworkSolution> solve_network(const NetworkProblem& problem, const MlOptions& options = {});

// The linearised cost of the problem's observations at node positions `at` (its own nodes when empty),
// as an information prior over the free nodes: what a round leaving a sliding window leaves behind.
// Headings of bearing observations are set to their best fit at `at` and marginalised out (Schur
// complement), so the prior involves positions only. The problem's own information prior is not
// included.
Result<InformationPrior> linearize_network(const NetworkProblem& problem, const std::vector<Vec2>& at = {});

// Each measurement's residual (measured − predicted, rad) at a solution of the problem: per observation,
// its angles (pair angles) or bearings in order. For gating gross errors.
std::vector<std::vector<double>> network_residuals(const NetworkProblem& problem, const NetworkSolution& solution);

// Each measurement's normalised residual r_j / (σ √S_jj) at a solution (Baarda's data snooping: the
// largest one is the most likely single fault, whatever the measurements' leverages); 0 for one no
// other measurement checks (S_jj ≈ 0).
std::vector<std::vector<double>> network_normalized_residuals(const NetworkProblem& problem, const NetworkSolution& solution);

// What each node's protection level needs from a solved window (integrity.hpp): its covariance, and
// the largest horizontal slope over the window's fault modes: every measurement (a fault on any of
// them moves every node it is tied to) and every pair of measurements of one observation. The
// information prior (marginalised rounds) and the priors count as fault-free information: their
// measurements passed the window's test while they were in it. Large windows use every core.
Result<std::vector<FaultSensitivity>> network_sensitivities(const NetworkProblem& problem, const NetworkSolution& solution);

// The Cramér-Rao bound of the joint fix at the problem's own node positions (measured values unused):
// what a schedule would achieve. `determined` flags nodes the geometry leaves free.
Result<NetworkSolution> network_crlb(const NetworkProblem& problem);

}  // namespace swarm::positioning
