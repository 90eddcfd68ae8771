#include "swarm/positioning/network.hpp"

#include "swarm/positioning/geometry.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace swarm::positioning {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct State {
  std::vector<Vec2> receivers;
  std::vector<double> headings;
  std::vector<Vec2> emitters;
};

// One receiver's linearisation: residuals r = measured - predicted, Jacobians of the prediction with
// respect to its own parameters (jp, m×n) and to the free emitter parameters (je, m×2F).
struct Linearisation {
  VectorXd r;
  MatrixXd jp;
  MatrixXd je;
};

void linearise(const NetworkProblem& problem, const std::vector<int>& free_index, const State& s, std::size_t i,
               Linearisation& out) {
  const NetworkReceiver& rx = problem.receivers[i];
  const Vec2& p = s.receivers[i];
  const bool bearings = problem.model == MeasurementModel::bearings;
  const int m = static_cast<int>(bearings ? rx.bearings.size() : rx.angles.size());
  const int n = bearings ? 3 : 2;
  const int f = 2 * static_cast<int>(std::count_if(free_index.begin(), free_index.end(), [](int k) { return k >= 0; }));
  out.r.setZero(m);
  out.jp.setZero(m, n);
  out.je.setZero(m, f);
  // ∂θ(p, e)/∂p = g and ∂θ/∂e = -g.
  auto add_emitter = [&](int row, int emitter, const Vec2& dtheta_de) {
    if (const int k = free_index[emitter]; k >= 0) out.je.block<1, 2>(row, 2 * k) += dtheta_de.transpose();
  };
  if (bearings) {
    for (int k = 0; k < m; ++k) {
      const IndexedBearing& b = rx.bearings[k];
      const Vec2& e = s.emitters[b.emitter];
      const Vec2 g = bearing_gradient(p, e);
      out.r(k) = wrap_angle(b.rad - (bearing_to(p, e) - s.headings[i]));
      out.jp.row(k) << g.x(), g.y(), -1.0;
      add_emitter(k, b.emitter, -g);
    }
  } else {
    for (int k = 0; k < m; ++k) {
      const IndexedAngle& a = rx.angles[k];
      const Vec2& ea = s.emitters[a.a];
      const Vec2& eb = s.emitters[a.b];
      const double d = wrap_angle(bearing_to(p, eb) - bearing_to(p, ea));
      const double sign = d < 0 ? -1.0 : 1.0;
      const Vec2 ga = bearing_gradient(p, ea), gb = bearing_gradient(p, eb);
      out.r(k) = a.rad - std::abs(d);
      out.jp.row(k) = sign * (gb - ga).transpose();
      add_emitter(k, a.b, -sign * gb);
      add_emitter(k, a.a, sign * ga);
    }
  }
}

double cost(const NetworkProblem& problem, const std::vector<int>& free_index, const State& s) {
  double sum = 0.0;
  Linearisation lin;
  for (std::size_t i = 0; i < problem.receivers.size(); ++i) {
    linearise(problem, free_index, s, i, lin);
    sum += lin.r.squaredNorm();
  }
  return sum;
}

}  // namespace

Result<NetworkSolution> solve_network(const NetworkProblem& problem, const MlOptions& options) {
  const std::size_t ne = problem.emitters.size();
  if (problem.anchored.size() != ne)
    return make_error(ErrorCode::invalid_input, "network: one anchored flag per emitter is required");
  std::vector<int> free_index(ne, -1);
  int free_count = 0;
  int anchors = 0;
  for (std::size_t e = 0; e < ne; ++e) {
    if (problem.anchored[e]) ++anchors;
    else free_index[e] = free_count++;
  }
  if (anchors < 2)
    return make_error(ErrorCode::too_few_emitters,
                      fmt::format("network: {} trusted emitter(s); two are needed to fix rotation and scale", anchors));
  const bool bearings = problem.model == MeasurementModel::bearings;
  const int n = bearings ? 3 : 2;
  const int f = 2 * free_count;

  State s;
  s.emitters = problem.emitters;
  for (const NetworkReceiver& rx : problem.receivers) {
    s.receivers.push_back(rx.start);
    Problem single{problem.model, problem.emitters, rx.angles, rx.bearings};
    s.headings.push_back(bearings ? best_heading(single, rx.start) : 0.0);
  }

  const std::size_t nr = problem.receivers.size();
  std::vector<Linearisation> lin(nr);
  std::vector<MatrixXd> a(nr), b(nr);
  std::vector<VectorXd> gp(nr);
  MatrixXd c(f, f);
  VectorXd ge(f);
  auto build = [&](const State& st) {
    c.setZero();
    ge.setZero();
    double sum = 0.0;
    for (std::size_t i = 0; i < nr; ++i) {
      linearise(problem, free_index, st, i, lin[i]);
      a[i] = lin[i].jp.transpose() * lin[i].jp;
      b[i] = lin[i].jp.transpose() * lin[i].je;
      gp[i] = lin[i].jp.transpose() * lin[i].r;
      c += lin[i].je.transpose() * lin[i].je;
      ge += lin[i].je.transpose() * lin[i].r;
      sum += lin[i].r.squaredNorm();
    }
    return sum;
  };

  NetworkSolution out;
  double sum = build(s);
  double lambda = 1e-3;
  for (int it = 0; it < options.max_iterations; ++it) {
    // Schur complement on the free emitters: S δe = ge - Σ Bᵀ A⁻¹ gp, then δp_i = A_i⁻¹ (gp_i - B_i δe).
    MatrixXd schur = c;
    VectorXd rhs = ge;
    std::vector<Eigen::LDLT<MatrixXd>> a_inv(nr);
    for (std::size_t i = 0; i < nr; ++i) {
      MatrixXd ad = a[i];
      for (int k = 0; k < n; ++k) ad(k, k) += lambda * std::max(a[i](k, k), 1e-300);
      a_inv[i].compute(ad);
      schur -= b[i].transpose() * a_inv[i].solve(b[i]);
      rhs -= b[i].transpose() * a_inv[i].solve(gp[i]);
    }
    for (int k = 0; k < f; ++k) schur(k, k) += lambda * std::max(c(k, k), 1e-300);
    const VectorXd de = f > 0 ? VectorXd(schur.ldlt().solve(rhs)) : VectorXd();
    State next = s;
    double step_sq = de.squaredNorm(), scale_sq = 0.0;
    for (std::size_t e = 0; e < ne; ++e)
      if (free_index[e] >= 0) next.emitters[e] += de.segment<2>(2 * free_index[e]);
    for (std::size_t i = 0; i < nr; ++i) {
      const VectorXd dp = a_inv[i].solve(f > 0 ? VectorXd(gp[i] - b[i] * de) : gp[i]);
      next.receivers[i] += dp.head<2>();
      if (bearings) next.headings[i] += dp(2);
      step_sq += dp.head<2>().squaredNorm();
      scale_sq += s.receivers[i].squaredNorm();
    }
    ++out.iterations;
    const double tol = options.step_tolerance * (std::sqrt(scale_sq) + options.step_tolerance);
    const bool small_step = std::sqrt(step_sq) <= tol;
    const double next_sum = cost(problem, free_index, next);
    if (std::isfinite(next_sum) && next_sum <= sum) {
      s = std::move(next);
      sum = build(s);
      lambda = std::max(lambda * 0.1, 1e-12);
      if (small_step) {
        out.converged = true;
        break;
      }
    } else {
      if (small_step) {
        out.converged = true;
        break;
      }
      lambda *= 10.0;
      if (lambda > 1e16) break;
    }
  }

  // Covariance from the undamped normal matrix: σ² times its inverse, by blocks.
  const double var = problem.sigma_rad * problem.sigma_rad;
  MatrixXd schur = c;
  std::vector<MatrixXd> a_inv(nr);
  for (std::size_t i = 0; i < nr; ++i) {
    Eigen::FullPivLU<MatrixXd> lu(a[i]);
    if (!lu.isInvertible())
      return make_error(ErrorCode::degenerate_geometry, fmt::format("network: receiver {} is not observable", i));
    a_inv[i] = lu.inverse();
    schur -= b[i].transpose() * a_inv[i] * b[i];
  }
  MatrixXd schur_inv(f, f);
  if (f > 0) {
    Eigen::FullPivLU<MatrixXd> lu(schur);
    if (!lu.isInvertible() || lu.rcond() < 1e-14)
      return make_error(ErrorCode::degenerate_geometry, "network: the free emitters are not observable from these receivers");
    schur_inv = lu.inverse();
  }
  out.receivers = s.receivers;
  out.emitters = s.emitters;
  for (std::size_t i = 0; i < nr; ++i) {
    if (bearings) out.headings.push_back(wrap_angle(s.headings[i]));
    MatrixXd cov = a_inv[i];
    if (f > 0) cov += a_inv[i] * b[i] * schur_inv * b[i].transpose() * a_inv[i];
    out.receiver_covariance.push_back(var * cov.topLeftCorner<2, 2>());
  }
  for (std::size_t e = 0; e < ne; ++e) {
    const int k = free_index[e];
    out.emitter_covariance.push_back(k >= 0 ? Eigen::Matrix2d(var * schur_inv.block<2, 2>(2 * k, 2 * k))
                                            : Eigen::Matrix2d::Zero());
  }
  out.sum_squared = sum;
  if (!out.converged)
    return make_error(ErrorCode::no_convergence,
                      fmt::format("network: no convergence in {} iterations", out.iterations));
  return out;
}

}  // namespace swarm::positioning
