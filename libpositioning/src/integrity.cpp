#include "swarm/positioning/integrity.hpp"

#include "swarm/positioning/chi_square.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace swarm::positioning {

std::string_view to_string(IntegrityState state) {
  switch (state) {
    case IntegrityState::ok: return "ok";
    case IntegrityState::unavailable: return "unavailable";
    case IntegrityState::alert: return "alert";
  }
  return "unknown";
}

double normal_upper_quantile(double p) {
  if (!(p > 0.0)) return std::numeric_limits<double>::infinity();
  if (!(p < 1.0)) return -std::numeric_limits<double>::infinity();
  // Q(x) = erfc(x/√2)/2 is monotone: bisection on a bracket wide enough for p down to 1e-300, then
  // a few Newton steps (Q' = −φ) to full precision.
  auto q = [](double x) { return 0.5 * std::erfc(x / std::numbers::sqrt2); };
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (q(mid) > p ? lo : hi) = mid;
  }
  double x = 0.5 * (lo + hi);
  for (int i = 0; i < 3; ++i) {
    const double phi = std::exp(-0.5 * x * x) / std::sqrt(2.0 * std::numbers::pi);
    if (!(phi > 0.0)) break;
    x += (q(x) - p) / phi;
  }
  return x;
}

double test_threshold(int dof, double p_fa) {
  if (dof < 1) return std::numeric_limits<double>::infinity();
  return chi_square_quantile(1.0 - p_fa, dof);
}

double detection_sigmas(int measurements, double p_fa) {
  // |z| > g has probability below √(2/π)·e^(−g²/2)/g ≤ e^(−g²/2) for g ≥ 1: g = √(2 ln(n/p_fa))
  // keeps a false exclusion among n below p_fa.
  const double n = std::max(measurements, 1);
  return std::max(4.0, std::sqrt(2.0 * std::log(n / std::clamp(p_fa, 1e-300, 1.0))));
}

double protection_level(const FaultSensitivity& s, const IntegrityParams& params) {
  if (!s.covariance.allFinite()) return std::numeric_limits<double>::infinity();
  const double risk = std::clamp(params.integrity_risk, 1e-300, 0.5);
  // Fault-free: |e|²/σ_major² is below a χ²(2) variable, whose tail beyond k² is e^(−k²/2).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (s.covariance + s.covariance.transpose()));
  const double sigma_major = std::sqrt(std::max(eig.eigenvalues().maxCoeff(), 0.0));
  const double sigma_h = std::sqrt(std::max(s.covariance.trace(), 0.0));
  const double k_ff = std::sqrt(-2.0 * std::log(0.5 * risk));
  const double fault_free = k_ff * sigma_major;
  // Faulted: some measurement of the n is off. Its prior, 1 − (1 − ε)^n, takes the other half.
  const double eps = std::clamp(params.fault_probability, 0.0, 1.0);
  const double p_fault = -std::expm1(s.measurements * std::log1p(-std::min(eps, 1.0 - 1e-16)));
  if (p_fault <= 0.5 * risk) return fault_free;  // faults are rarer than the risk
  if (s.dof < 1 || !(s.detection_sigmas > 0.0)) return std::numeric_limits<double>::infinity();
  const double k_md = normal_upper_quantile(std::min(0.5, 0.5 * risk / p_fault));
  const double faulted = s.max_slope_m * (s.detection_sigmas + k_md) + k_md * sigma_h;
  return std::max(fault_free, faulted);
}

IntegrityState state_for(double protection_level_m, const IntegrityParams& params) {
  if (!std::isfinite(protection_level_m)) return IntegrityState::unavailable;
  return params.alert_limit_m > 0.0 && protection_level_m > params.alert_limit_m ? IntegrityState::unavailable : IntegrityState::ok;
}

DualFaultVertices dual_fault_vertices(const Eigen::Matrix2d& s_ff, double sigma_rad) {
  DualFaultVertices out;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(0.5 * (s_ff + s_ff.transpose()));
  const Eigen::Vector2d lambda = eig.eigenvalues();  // ascending
  constexpr double kSingular = 1e-9;                 // S's entries lie in [0, 1]
  const Eigen::Vector2d d(sigma_rad * std::sqrt(std::max(s_ff(0, 0), 0.0)), sigma_rad * std::sqrt(std::max(s_ff(1, 1), 0.0)));
  if (lambda(1) <= kSingular) {
    out.unseen = eig.eigenvectors();
    return out;
  }
  if (lambda(0) <= kSingular) {
    // f = α·seen + β·unseen: only α shifts w, by α·D⁻¹S_FF·seen; |α| is bounded by its larger entry.
    out.unseen = eig.eigenvectors().col(0);
    const Eigen::Vector2d seen = eig.eigenvectors().col(1);
    const Eigen::Vector2d shift = (s_ff * seen).cwiseQuotient(d);
    const double alpha = 1.0 / shift.cwiseAbs().maxCoeff();
    out.vertices.col(0) = alpha * seen;
    out.vertices.col(1) = alpha * seen;
    return out;
  }
  const Eigen::Matrix2d to_f = s_ff.inverse() * d.asDiagonal();  // w shift (in σ) → fault
  out.vertices.col(0) = to_f * Eigen::Vector2d(1.0, 1.0);
  out.vertices.col(1) = to_f * Eigen::Vector2d(1.0, -1.0);
  return out;
}

FaultSensitivity dense_sensitivity(const Eigen::MatrixXd& jacobian, double sigma_rad, Eigen::Index measurements) {
  FaultSensitivity out;
  const auto n = jacobian.rows(), p = jacobian.cols();
  const Eigen::Index faulty = measurements < 0 ? n : std::min(measurements, n);
  out.measurements = static_cast<int>(faulty);
  out.dof = static_cast<int>(n - p);
  const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-14)) {
    out.covariance = Eigen::Matrix2d::Constant(std::numeric_limits<double>::infinity());
    return out;
  }
  const Eigen::MatrixXd inverse = ldlt.solve(Eigen::MatrixXd::Identity(p, p));
  out.covariance = sigma_rad * sigma_rad * inverse.topLeftCorner<2, 2>();
  const Eigen::MatrixXd k = inverse * jacobian.transpose();  // p × n: parameter error per unit measurement error
  const Eigen::MatrixXd s = Eigen::MatrixXd::Identity(n, n) - jacobian * k;  // S = I − H
  constexpr double kNegligible = 1e-9;  // m: a move below a nanometre is none
  const double inf = std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (Eigen::Index j = 0; j < faulty; ++j) {
    const double h = k.col(j).head<2>().norm() * sigma_rad;
    if (h <= kNegligible) continue;
    // A measurement the others cannot check (S_jj ≈ 0) can move the fix unseen: no bound.
    worst = std::max(worst, s(j, j) > 1e-12 ? h / std::sqrt(s(j, j)) : inf);
  }
  for (Eigen::Index j = 0; j < faulty; ++j)
    for (Eigen::Index i = j + 1; i < faulty; ++i) {
      Eigen::Matrix2d moves;  // horizontal move per unit fault on each
      moves << k.col(j).head<2>(), k.col(i).head<2>();
      Eigen::Matrix2d s_ff;
      s_ff << s(j, j), s(j, i), s(i, j), s(i, i);
      const DualFaultVertices v = dual_fault_vertices(s_ff, sigma_rad);
      if (v.unseen.cols() > 0 && (moves * v.unseen).colwise().norm().maxCoeff() > kNegligible / std::max(sigma_rad, 1e-300)) {
        worst = inf;
        continue;
      }
      worst = std::max(worst, (moves * v.vertices).colwise().norm().maxCoeff());
    }
  out.max_slope_m = worst;
  return out;
}

Eigen::VectorXd dense_normalized_residuals(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& residuals, double sigma_rad,
                                           Eigen::Index measurements) {
  const auto n = jacobian.rows();
  const Eigen::Index tested = measurements < 0 ? n : std::min(measurements, n);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(tested);
  const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success || !(sigma_rad > 0.0)) return w;
  const Eigen::MatrixXd s = Eigen::MatrixXd::Identity(n, n) - jacobian * ldlt.solve(jacobian.transpose());
  const Eigen::VectorXd r = s * residuals;  // what the model cannot absorb
  for (Eigen::Index j = 0; j < tested; ++j)
    if (s(j, j) > 1e-12) w(j) = r(j) / (sigma_rad * std::sqrt(s(j, j)));
  return w;
}

}  // namespace swarm::positioning
