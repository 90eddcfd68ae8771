// Integrity primitives: the pair-angle parity screen (detection and exclusion with planted faults),
// the protection level's ingredients against brute force, and its reference quantiles.
#include "swarm/positioning/geometry.hpp"
#include "swarm/positioning/integrity.hpp"
#include "swarm/positioning/parity.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <map>

#include <cmath>
#include <numbers>
#include <random>

namespace swarm::positioning {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSigma = 0.1 * kDeg;

struct Screened {
  std::vector<IndexedAngle> angles;
  std::vector<double> guess;
};

// A receiver at `p` measuring the pair angles of four emitters with noise, `faults` added to the
// angles they name (by index), and a guess of the directions from a point 8 m off.
Screened measure(const Vec2& p, const std::map<int, double>& faults, std::uint64_t seed) {
  const std::vector<Vec2> e = {{0, 0}, {100, 0}, {-50, 86.6}, {-50, -86.6}};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, kSigma);
  Screened s;
  int k = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j, ++k) {
      const auto f = faults.find(k);
      s.angles.push_back({i, j, subtended_angle(p, e[i], e[j]) + n(rng) + (f == faults.end() ? 0.0 : f->second)});
    }
  for (const Vec2& x : e) s.guess.push_back(bearing_to(p + Vec2(6, -5), x));
  return s;
}

TEST(Parity, CleanAnglesPassWithThreeRelationsAndNothingExcluded) {
  const Screened s = measure({30, 70}, {}, 1);
  const ParityScreen r = screen_pair_angles(s.angles, s.guess, kSigma);
  EXPECT_TRUE(r.consistent);
  EXPECT_TRUE(r.excluded.empty());
  EXPECT_EQ(r.dof, 3);  // six angles, three free directions
  EXPECT_LT(r.statistic, 16.27);  // χ²(3) at 1 − 1e-3
}

TEST(Parity, OnePlantedFaultIsExcludedWhereverTheReceiverIs) {
  // Several receivers and every angle in turn: a 5° error on it is found and only it is excluded.
  int excluded_right = 0, cases = 0;
  for (const Vec2& p : {Vec2(30, 70), Vec2(-60, 20), Vec2(40, -80), Vec2(120, 60)}) {
    for (int k = 0; k < 6; ++k) {
      const Screened s = measure(p, {{k, 5.0 * kDeg}}, 10 + static_cast<std::uint64_t>(k));
      const ParityScreen r = screen_pair_angles(s.angles, s.guess, kSigma);
      ++cases;
      if (r.consistent && r.excluded == std::vector<int>{k}) ++excluded_right;
      // Never a wrong exclusion that keeps the fault: either the right one, or an alert.
      if (r.consistent) {
        EXPECT_EQ(r.excluded, std::vector<int>{k}) << "receiver " << p.transpose() << " angle " << k;
      }
    }
  }
  EXPECT_GE(excluded_right, cases - 2);
}

TEST(Parity, TwoFaultsAreExcludedOrAlertedNeverKept) {
  const Screened s = measure({30, 70}, {{0, 4.0 * kDeg}, {5, -6.0 * kDeg}}, 3);
  const ParityScreen r = screen_pair_angles(s.angles, s.guess, kSigma);
  if (r.consistent) {
    EXPECT_EQ(r.excluded, (std::vector<int>{0, 5}));
  }
}

TEST(Parity, ThreeEmittersDetectButCannotExclude) {
  // Three angles, two free directions: one relation, a fault is seen and cannot be placed.
  const std::vector<Vec2> e = {{0, 0}, {100, 0}, {-50, 86.6}};
  const Vec2 p(30, 70);
  std::vector<IndexedAngle> a = {{0, 1, subtended_angle(p, e[0], e[1]) + 3 * kDeg}, {0, 2, subtended_angle(p, e[0], e[2])},
                                 {1, 2, subtended_angle(p, e[1], e[2])}};
  std::vector<double> guess;
  for (const Vec2& x : e) guess.push_back(bearing_to(p, x));
  const ParityScreen r = screen_pair_angles(a, guess, kSigma);
  EXPECT_FALSE(r.consistent);
  EXPECT_TRUE(r.excluded.empty());
}

TEST(Integrity, NormalQuantilesMatchTheirReferenceValues) {
  EXPECT_NEAR(normal_upper_quantile(1e-3), 3.0902, 1e-4);
  EXPECT_NEAR(normal_upper_quantile(1e-5), 4.2649, 1e-4);
  EXPECT_NEAR(normal_upper_quantile(1e-7), 5.1993, 1e-4);
  EXPECT_NEAR(test_threshold(1, 1e-3), 10.83, 0.01);
  EXPECT_NEAR(test_threshold(3, 1e-3), 16.27, 0.01);
}

// A small bearing model: the receiver at the origin, bearings to five emitters, unknowns (x, y, ψ).
Eigen::MatrixXd bearing_jacobian() {
  const std::vector<Vec2> e = {{100, 0}, {0, 80}, {-90, 10}, {20, -120}, {70, 70}};
  Eigen::MatrixXd j(5, 3);
  for (int i = 0; i < 5; ++i) {
    const Vec2 g = bearing_gradient(Vec2::Zero(), e[static_cast<std::size_t>(i)]);
    j.row(i) << g.x(), g.y(), -1.0;
  }
  return j;
}

// The largest |D f| over the biases f whose normalised-residual shifts W f lie on the boundary of the
// unit square (every point of its four edges on a grid, corners included): D the moves per unit bias
// on each of two measurements, W the shifts of their two normalised residuals. What a dual fault the
// test just misses can do, searched over the whole boundary rather than at the corners alone.
double largest_error_on_boundary(const Eigen::Matrix2d& d, const Eigen::Matrix2d& w) {
  const Eigen::Matrix2d to_bias = w.inverse();
  double best = 0.0;
  constexpr int kSteps = 2000;
  for (int i = 0; i <= kSteps; ++i) {
    const double t = -1.0 + 2.0 * i / kSteps;
    for (const Eigen::Vector2d& g : {Eigen::Vector2d(1.0, t), Eigen::Vector2d(-1.0, t), Eigen::Vector2d(t, 1.0), Eigen::Vector2d(t, -1.0)})
      best = std::max(best, (d * to_bias * g).norm());
  }
  return best;
}

TEST(Integrity, SlopesAreWhatPlantedBiasesDoToTheFixAndToItsResiduals) {
  const Eigen::MatrixXd j = bearing_jacobian();
  const FaultSensitivity s = dense_sensitivity(j, kSigma);
  EXPECT_EQ(s.dof, 2);
  // Brute force: a bias on one measurement, or on two at once in every proportion; the least-squares
  // error it causes over the shift it gives the larger of its measurements' normalised residuals
  // (each residual per unit bias on its own measurement is S_jj, measured the same way).
  const Eigen::MatrixXd normal = j.transpose() * j;
  auto planted = [&](const Eigen::VectorXd& bias) {
    const Eigen::VectorXd dx = normal.ldlt().solve(j.transpose() * bias);
    return std::pair<Eigen::Vector2d, Eigen::VectorXd>{dx.head<2>(), bias - j * dx};
  };
  auto unit = [](int k) {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(5);
    b(k) = 1.0;
    return b;
  };
  Eigen::VectorXd s_jj(5);
  for (int k = 0; k < 5; ++k) s_jj(k) = planted(unit(k)).second(k);
  auto shift = [&](const Eigen::VectorXd& residual, int k) { return residual(k) / (kSigma * std::sqrt(s_jj(k))); };
  double single = 0.0, dual = 0.0;
  for (int k = 0; k < 5; ++k) {
    const auto [dk, rk] = planted(unit(k));
    single = std::max(single, dk.norm() / std::abs(shift(rk, k)));
    for (int m = k + 1; m < 5; ++m) {
      const auto [dm, rm] = planted(unit(m));
      Eigen::Matrix2d d, w;
      d << dk, dm;
      w << shift(rk, k), shift(rm, k), shift(rk, m), shift(rm, m);
      dual = std::max(dual, largest_error_on_boundary(d, w));
    }
  }
  EXPECT_GT(dual, single);  // a pair can hide better than either of its measurements
  EXPECT_NEAR(s.max_slope_m, dual, 1e-9 * dual);
  const Eigen::Matrix2d cov = kSigma * kSigma * normal.inverse().topLeftCorner<2, 2>();
  EXPECT_TRUE(s.covariance.isApprox(cov, 1e-9));
  // Rows past `measurements` are fault-free: with only the first two faulty, only they count.
  EXPECT_LT(dense_sensitivity(j, kSigma, 2).max_slope_m, s.max_slope_m);
}

// Four bearings and three unknowns (x, y, heading) leave one degree of freedom: every pair of them
// holds a combination the fit absorbs, which moves the fix without moving any residual. A dual fault
// is then unbounded, though each single one is seen.
TEST(Integrity, ADualFaultTheResidualsCannotSeeLeavesNoBound) {
  const Eigen::MatrixXd j = bearing_jacobian().topRows(4);
  const FaultSensitivity s = dense_sensitivity(j, kSigma);
  EXPECT_EQ(s.dof, 1);
  EXPECT_TRUE(std::isinf(s.max_slope_m));
  EXPECT_TRUE(std::isfinite(dense_sensitivity(j, kSigma, 1).max_slope_m));  // one faulty row: seen
  Eigen::Matrix2d rank_one;  // S_FF of two measurements with one redundancy between them
  rank_one << 0.5, 0.5, 0.5, 0.5;
  const DualFaultVertices v = dual_fault_vertices(rank_one, kSigma);
  ASSERT_EQ(v.unseen.cols(), 1);
  EXPECT_NEAR(std::abs(v.unseen.col(0).dot(Eigen::Vector2d(1.0, -1.0).normalized())), 1.0, 1e-12);  // equal and opposite
  // The seen combination, scaled to shift the residuals by one σ: (1, 1)/√2 shifts each by
  // S·f / (σ√0.5) = (0.5·√2)/(σ·√0.5) = 1/σ per unit of it, so a unit shift is σ of it.
  EXPECT_NEAR(v.vertices.col(0).norm(), kSigma, 1e-12 * kSigma);
  Eigen::Matrix2d nothing_checks = Eigen::Matrix2d::Zero();
  EXPECT_EQ(dual_fault_vertices(nothing_checks, kSigma).unseen.cols(), 2);
}

TEST(Integrity, ProtectionLevelBoundsTheWorstUndetectedBiasAndNeedsRedundancy) {
  const Eigen::MatrixXd j = bearing_jacobian();
  FaultSensitivity s = dense_sensitivity(j, kSigma);
  IntegrityParams p;
  p.fault_probability = 0.05;
  const double pl = protection_level(s, p);
  ASSERT_TRUE(std::isfinite(s.max_slope_m));
  // Not tested, no bound; tested at k_det, the largest fault it misses (mean shift k_det + k_md)
  // moves the fix by max slope × (k_det + k_md), plus the noise's k_md·σ_H.
  EXPECT_TRUE(std::isinf(pl));
  s.detection_sigmas = 4.5;
  const double k_md = normal_upper_quantile(0.5e-5 / (1.0 - std::pow(0.95, 5)));
  const double faulted = s.max_slope_m * (4.5 + k_md) + k_md * std::sqrt(s.covariance.trace());
  EXPECT_GT(faulted, std::sqrt(-2.0 * std::log(0.5e-5)) * kSigma);  // the faulted term is the level here
  EXPECT_NEAR(protection_level(s, p), faulted, 1e-12 * faulted);
  // Fault-free only (faults rarer than the risk): k·σ_major with k = √(−2 ln(risk/2)).
  p.fault_probability = 0.0;
  const double sigma_major = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(s.covariance).eigenvalues().maxCoeff());
  EXPECT_NEAR(protection_level(s, p), std::sqrt(-2.0 * std::log(0.5e-5)) * sigma_major, 1e-12);
  p.fault_probability = 0.05;
  s.dof = 0;  // no redundancy: a fault could not be seen at all
  EXPECT_TRUE(std::isinf(protection_level(s, p)));
  p.alert_limit_m = 1.0;
  EXPECT_EQ(state_for(protection_level(s, p), p), IntegrityState::unavailable);
  EXPECT_EQ(state_for(0.5, p), IntegrityState::ok);
}

}  // namespace
}  // namespace swarm::positioning
