#pragma once
// Navigation integrity: is a fix good enough to act on, and how far off can it be without anyone
// noticing? The GNSS answer (RAIM), mapped onto angle measurements (docs/integrity.md):
//
//   detection   data snooping (Baarda): every measurement's normalised residual wⱼ = rⱼ/(σ√Sⱼⱼ)
//               (S = I − JK, K = (JᵀJ)⁻¹Jᵀ) within ±k_det, k_det the detection threshold in σ;
//   exclusion   the faulty measurements are found and left out (pair-angle parity per receiver,
//               parity.hpp; the largest wⱼ in turn in the estimator) and the test is passed again;
//   protection  the horizontal protection level (HPL): a radius the position error exceeds, while
//               the fix is reported ok, with probability at most the integrity risk:
//               HPL = max(k_ff·σ_major, max over fault modes of Hslope·(k_det + k_md) + k_md·σ_H).
//               A fault that shifts the mean of a tested wⱼ past k_det + k_md is missed with
//               probability below P_MD; Hslope is the horizontal error per unit of that shift
//               (for one measurement |K_hj|·σ/√Sⱼⱼ). k_ff bounds the fault-free error at half the
//               risk, k_md = Q⁻¹(P_MD) with P_MD = (risk/2) / P(a fault among the n measurements);
//               the position noise is independent of the residuals (KS = 0), so the two add.
//   fault modes every single measurement, and every pair of one receiver's measurements of one round
//               (a dual fault: with a few per cent of the angles off, two among a receiver's six are
//               off in 3 % of its rounds, and two can mimic a moved receiver that one cannot). A
//               pair F's faults the test misses shift (w_F) by at most k_det + k_md each: f in the
//               parallelogram D⁻¹S_FF f ∈ [−1, 1]², D = diag(σ√Sⱼⱼ), whose vertices bound
//               Hslope = max |K_hF S_FF⁻¹ D (1, ±1)|; unbounded when S_FF is singular and its null
//               combination moves the fix. Three or more faults in one receiver's round are not
//               monitored (docs/integrity.md gives their prior).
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
  double max_slope_m = 0.0;  // the largest Hslope over the fault modes: horizontal error per σ of w shift, m
  int measurements = 0;      // n: the measurements that may be faulty
  int dof = 0;               // n − p: none, and no fault can be seen
  double detection_sigmas = 0.0;  // k_det: every tested |wⱼ| is within it (0: not tested, no bound)
};

// Q⁻¹(p): the standard normal's upper quantile, 0 < p < 1.
double normal_upper_quantile(double p);

// The residual test's threshold T² for `dof` degrees of freedom at false-alarm probability p_fa.
double test_threshold(int dof, double p_fa);


// The horizontal protection level (m). Infinite when the test has no redundancy (dof < 1) or was not
// run (detection_sigmas 0): a fault could not be detected at all.
double protection_level(const FaultSensitivity& s, const IntegrityParams& params);

// ok or unavailable by the alert limit.
IntegrityState state_for(double protection_level_m, const IntegrityParams& params);

// A dual fault's undetected combinations: the two fault vectors f whose w shifts are (±1, ±1) σ, as
// columns of S_FF⁻¹D (multiply by a measurement pair's moves K_hF for the vertices' errors). With
// S_FF singular, `unseen` holds the combinations the test cannot see (unit vectors; their moves must
// be nil for the slope to be finite) and `vertices` the seen one scaled to a unit shift (or zero when
// neither is seen). `s_ff`: the pair's block of S; `sigma_rad`: the noise.
struct DualFaultVertices {
  Eigen::Matrix2d vertices = Eigen::Matrix2d::Zero();
  Eigen::Matrix<double, 2, Eigen::Dynamic> unseen;  // 0, 1 or 2 columns
};
DualFaultVertices dual_fault_vertices(const Eigen::Matrix2d& s_ff, double sigma_rad);

// The detection threshold k_det of data snooping over n measurements: the normal quantile that keeps
// the chance of one false exclusion among them at p_fa (Šidák), at least 4σ.
double detection_sigmas(int measurements, double p_fa);

// Sensitivity of a small dense linear model of one receiver's round: `jacobian` holds one row per
// measurement (rad per unit of each parameter; the first two columns are the horizontal position, m),
// σ the noise (rad). The first `measurements` rows (all when negative) are fault modes, single and in
// pairs; the rest are fault-free (a prior's rows). `detection_sigmas` is left 0 for the caller.
FaultSensitivity dense_sensitivity(const Eigen::MatrixXd& jacobian, double sigma_rad, Eigen::Index measurements = -1);

// The normalised residuals wⱼ = rⱼ/(σ√Sⱼⱼ) of the same model's first `measurements` rows at
// `residuals` (rad; 0 for a row no other checks).
Eigen::VectorXd dense_normalized_residuals(const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& residuals, double sigma_rad,
                                           Eigen::Index measurements = -1);

}  // namespace swarm::positioning
