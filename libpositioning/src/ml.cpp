#include "swarm/positioning/ml.hpp"

#include "damping.hpp"
#include "swarm/positioning/geometry.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace swarm::positioning {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// Accumulates JᵀJ and Jᵀr where J = ∂(predicted)/∂params; r = measured - predicted. Heading-free
// rows for pair angles leave the third row and column zero.
void accumulate(const Problem& problem, const Vec2& p, double psi, Mat3& jtj, Vec3& jtr, double& sum_sq) {
  jtj.setZero();
  jtr.setZero();
  sum_sq = 0.0;
  if (problem.model == MeasurementModel::pair_angles) {
    for (const IndexedAngle& m : problem.angles) {
      const Vec2& ea = problem.emitters[m.a];
      const Vec2& eb = problem.emitters[m.b];
      const double signed_angle = wrap_angle(bearing_to(p, eb) - bearing_to(p, ea));
      // ∂|δ|/∂p = sign(δ)·(g_b - g_a)  (docs/problem.md: h = g_j - g_i)
      const Vec2 h = (signed_angle < 0 ? -1.0 : 1.0) * (bearing_gradient(p, eb) - bearing_gradient(p, ea));
      const double r = m.rad - std::abs(signed_angle);
      jtj.topLeftCorner<2, 2>() += h * h.transpose();
      jtr.head<2>() += h * r;
      sum_sq += r * r;
    }
  } else {
    for (const IndexedBearing& m : problem.bearings) {
      const Vec2& e = problem.emitters[m.emitter];
      const Vec3 row(bearing_gradient(p, e).x(), bearing_gradient(p, e).y(), -1.0);  // β = θ(p) - ψ
      const double r = wrap_angle(m.rad - (bearing_to(p, e) - psi));
      jtj += row * row.transpose();
      jtr += row * r;
      sum_sq += r * r;
    }
  }
}

}  // namespace

Eigen::Matrix3d normal_matrix(const Problem& problem, const Vec2& p) {
  Mat3 jtj;
  Vec3 jtr;
  double s;
  accumulate(problem, p, 0.0, jtj, jtr, s);
  return jtj;
}

MlFit refine(const Problem& problem, const Vec2& start, const MlOptions& options) {
  const int n = problem.parameter_count();
  const bool with_heading = n == 3;
  Vec3 params(start.x(), start.y(), with_heading ? best_heading(problem, start) : 0.0);

  Mat3 jtj;
  Vec3 jtr;
  double sum_sq;
  accumulate(problem, params.head<2>(), params.z(), jtj, jtr, sum_sq);

  MlFit fit;
  detail::Damping damping;
  for (int it = 0; it < options.max_iterations; ++it) {
    // Marquardt's scaling: damp each parameter by its own curvature, so metres and radians mix.
    Mat3 a = jtj;
    for (int k = 0; k < n; ++k) a(k, k) += damping.lambda() * std::max(jtj(k, k), 1e-300);
    if (!with_heading) a(2, 2) = 1.0;
    // Gauss-Newton on r(params) = measured - f(params): J_r = -J, so the step solves a Δ = Jᵀr.
    const Vec3 delta = a.ldlt().solve(jtr);
    const Vec3 next = params + delta;
    Mat3 jtj_next;
    Vec3 jtr_next;
    double sum_next;
    accumulate(problem, next.head<2>(), next.z(), jtj_next, jtr_next, sum_next);
    ++fit.iterations;
    const double tol = options.step_tolerance * (params.head(n).norm() + options.step_tolerance);
    const bool small_step = delta.head(n).norm() <= tol;
    const bool improved = std::isfinite(sum_next) && sum_next <= sum_sq;
    if (improved) {
      params = next;
      jtj = jtj_next;
      jtr = jtr_next;
      sum_sq = sum_next;
    }
    const auto step = damping.after(improved, small_step);
    if (step == detail::Damping::Next::converged) fit.converged = true;
    if (step != detail::Damping::Next::iterate) break;
  }
  fit.position = params.head<2>();
  fit.heading_rad = with_heading ? wrap_angle(params.z()) : 0.0;
  fit.normal = jtj;
  fit.sum_squared = sum_sq;
  return fit;
}

}  // namespace swarm::positioning
