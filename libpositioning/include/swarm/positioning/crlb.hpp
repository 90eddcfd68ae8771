#pragma once
// Cramér-Rao lower bound on the position error of a receiver at p, for iid Gaussian angle noise σ.
//   bearings, heading unknown: J = (1/σ²)[Σ g gᵀ - (1/N)(Σ g)(Σ g)ᵀ]
//   pair angles (i, j):        J = (1/σ²) Σ h hᵀ,  h = g_j - g_i
// with g = (sin φ, -cos φ)/|e - p| (docs/problem.md). RMSE >= sqrt(trace(J⁻¹)).

#include "swarm/positioning/problem.hpp"

#include <Eigen/Core>
#include <optional>

namespace swarm::positioning {

struct Crlb {
  Eigen::Matrix2d fisher;      // J
  Eigen::Matrix2d covariance;  // J⁻¹
  double rmse_m = 0.0;         // sqrt(trace(J⁻¹))
};

// Fisher information of the position (heading eliminated for bearings). Measured values in the
// problem are not used: the bound depends on geometry only.
Eigen::Matrix2d fisher_information(const Problem& problem, const Vec2& p, double sigma_rad);

// nullopt when J is singular (fewer than two independent directions: no fix).
std::optional<Crlb> crlb(const Problem& problem, const Vec2& p, double sigma_rad);

// Reciprocal condition number of the unit-noise Fisher information: 0 for an unobservable geometry.
double observability(const Problem& problem, const Vec2& p);

}  // namespace swarm::positioning
