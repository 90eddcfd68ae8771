#pragma once
// Maximum-likelihood refinement: Levenberg-Marquardt on all measurements (iid Gaussian angle noise),
// started from a closed form. Parameters are (x, y) for pair angles and (x, y, ψ) for bearings.

#include "swarm/positioning/problem.hpp"

#include <Eigen/Core>

namespace swarm::positioning {

struct MlOptions {
  int max_iterations = 50;
  double step_tolerance = 1e-12;  // converged when |Δ| <= tol·(|params| + tol)
};

struct MlFit {
  Vec2 position = Vec2::Zero();
  double heading_rad = 0.0;                          // bearings only
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();  // JᵀJ at the fit (rad⁻² units), top-left n×n used
  double sum_squared = 0.0;                          // Σ r² (rad²)
  int iterations = 0;
  bool converged = false;
};

MlFit refine(const Problem& problem, const Vec2& start, const MlOptions& options = {});

// JᵀJ of the residuals at (p, psi): the Fisher information for unit noise.
Eigen::Matrix3d normal_matrix(const Problem& problem, const Vec2& p);

}  // namespace swarm::positioning
