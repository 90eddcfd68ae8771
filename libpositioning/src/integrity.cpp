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
  if (s.dof < 1) return std::numeric_limits<double>::infinity();
  const double p_md = std::min(0.5, 0.5 * risk / p_fault);
  const double t = std::sqrt(test_threshold(s.dof, params.false_alarm));
  const double faulted = s.max_slope_m * t + normal_upper_quantile(p_md) * sigma_h;
  return std::max(fault_free, faulted);
}

IntegrityState state_for(double protection_level_m, const IntegrityParams& params) {
  if (!std::isfinite(protection_level_m)) return IntegrityState::unavailable;
  return params.alert_limit_m > 0.0 && protection_level_m > params.alert_limit_m ? IntegrityState::unavailable : IntegrityState::ok;
}

FaultSensitivity dense_sensitivity(const Eigen::MatrixXd& jacobian, double sigma_rad) {
  FaultSensitivity out;
  const auto n = jacobian.rows(), p = jacobian.cols();
  out.measurements = static_cast<int>(n);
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
  for (Eigen::Index j = 0; j < n; ++j) {
    const double s = 1.0 - jacobian.row(j).dot(k.col(j));  // S_jj
    const double h = k.col(j).head<2>().norm();
    if (h == 0.0) continue;
    // A measurement the others cannot check (S_jj ≈ 0) can move the fix unseen: no bound.
    out.max_slope_m = std::max(out.max_slope_m, s > 1e-12 ? h * sigma_rad / std::sqrt(s) : std::numeric_limits<double>::infinity());
  }
  return out;
}

}  // namespace swarm::positioning
