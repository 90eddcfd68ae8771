#pragma once
// Navigation integrity: is a fix good enough to act on, and how far off can it be without anyone
// noticing? The GNSS answer (RAIM), mapped onto angle measurements (docs/integrity.md):
//
//   detection   the residual test q = Σ (r/σ)² ~ χ²(n − p) fault-free; q above T² (the 1 − P_FA
//               quantile) is a fault detected;
//   exclusion   the faulty measurements are found and left out (pair-angle parity per receiver,
//               parity.hpp; the window's gate in the estimator) and the test is passed again;
//   protection  the horizontal protection level (HPL): a radius the position error exceeds, while
//               the fix is reported ok, with probability at most the integrity risk. Weighted RAIM
//               (Walter & Enge 1995): HPL = max(k_ff·σ_major, max_j Hslope_j·T + k_md·σ_H), where
//               Hslope_j = |K_hj|·σ/√S_jj is the horizontal error per unit of test statistic a fault
//               on measurement j causes (K = (JᵀJ)⁻¹Jᵀ, S = I − JK), k_ff bounds the fault-free
//               error at half the risk and k_md = Q⁻¹(P_MD) with P_MD = (risk/2) / P(a fault among
//               the n measurements).
//
// State of a fix: ok (PL ≤ alert limit), unavailable (PL > alert limit: not acted on), alert (a fault
// detected and not excluded: not acted on).

#include "swarm/positioning/measurement.hpp"

#include <Eigen/Core>

#include <string_view>

namespace swarm::positioning {

enum class IntegrityState { ok, unavailable, alert };
std::string_view to_string(IntegrityState state);

struct IntegrityParams {
  double integrity_risk = 1e-5;     // per estimate: P(error > HPL while the fix is ok)
  double alert_limit_m = 0.0;       // HPL above it: unavailable (0: no limit)
  double fault_probability = 1e-5;  // prior of a gross error per measurement (the sensor's outlier rate)
  double false_alarm = 1e-3;        // of the residual test, fault-free
};

// What a fix's protection level is computed from: its linear model at the solution.
struct FaultSensitivity {
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // fault-free, m²
  double max_slope_m = 0.0;  // max_j Hslope_j: horizontal error per unit √(test statistic), m
  int measurements = 0;      // n: the fault modes (one per measurement)
  int dof = 0;               // n − p of the residual test
};

// Q⁻¹(p): the standard normal's upper quantile, 0 < p < 1.
double normal_upper_quantile(double p);

// The residual test's threshold T² for `dof` degrees of freedom at false-alarm probability p_fa.
double test_threshold(int dof, double p_fa);

// The horizontal protection level (m). Infinite when the test has no redundancy (dof < 1): a fault
// could not be detected at all.
double protection_level(const FaultSensitivity& s, const IntegrityParams& params);

// ok or unavailable by the alert limit.
IntegrityState state_for(double protection_level_m, const IntegrityParams& params);

// Sensitivity of a small dense linear model: `jacobian` holds one row per measurement (rad per unit
// of each parameter; the first two columns are the horizontal position, m), σ the noise (rad).
FaultSensitivity dense_sensitivity(const Eigen::MatrixXd& jacobian, double sigma_rad);

}  // namespace swarm::positioning
