#include "swarm/positioning/crlb.hpp"

#include "swarm/positioning/geometry.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace swarm::positioning {

Eigen::Matrix2d fisher_information(const Problem& problem, const Vec2& p, double sigma_rad) {
  Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
  if (problem.model == MeasurementModel::pair_angles) {
    for (const IndexedAngle& m : problem.angles) {
      const Vec2 h = bearing_gradient(p, problem.emitters[m.b]) - bearing_gradient(p, problem.emitters[m.a]);
      j += h * h.transpose();
    }
  } else {
    Vec2 sum = Vec2::Zero();
    for (const IndexedBearing& m : problem.bearings) {
      const Vec2 g = bearing_gradient(p, problem.emitters[m.emitter]);
      j += g * g.transpose();
      sum += g;
    }
    if (!problem.bearings.empty()) j -= sum * sum.transpose() / static_cast<double>(problem.bearings.size());
  }
  return j / (sigma_rad * sigma_rad);
}

double observability(const Problem& problem, const Vec2& p) {
  const Eigen::Matrix2d j = fisher_information(problem, p, 1.0);
  const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(j, Eigen::EigenvaluesOnly).eigenvalues();
  if (!(ev(1) > 0.0)) return 0.0;
  return std::max(ev(0), 0.0) / ev(1);
}

std::optional<Crlb> crlb(const Problem& problem, const Vec2& p, double sigma_rad) {
  if (observability(problem, p) < 1e-12) return std::nullopt;
  Crlb out;
  out.fisher = fisher_information(problem, p, sigma_rad);
  out.covariance = out.fisher.inverse();
  out.rmse_m = std::sqrt(out.covariance.trace());
  return out;
}

}  // namespace swarm::positioning
