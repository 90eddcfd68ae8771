// Cramér-Rao bound: docs/problem.md's worked example, rank deficiency, and agreement with the ML normal matrix.
#include "contest_geometry.hpp"
#include "swarm/positioning/crlb.hpp"
#include "swarm/positioning/ml.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

namespace swarm::positioning {
namespace {

using testing::deg;
using testing::nominal_slot;

TEST(Crlb, MatchesTheWorkedExampleForFy02WithFourEmitters) {
  // docs/problem.md: receiver FY02 at its slot, emitters FY00, FY01, FY04, FY07, σ = 0.1°: ≈ 0.43 m.
  const Problem p = make_problem(MeasurementModel::bearings,
                                 {nominal_slot(0), nominal_slot(1), nominal_slot(4), nominal_slot(7)}, nominal_slot(2));
  const auto bound = crlb(p, nominal_slot(2), deg(0.1));
  ASSERT_TRUE(bound.has_value());
  EXPECT_NEAR(bound->rmse_m, 0.43, 0.005);
}

TEST(Crlb, TwoEmittersGiveNoFix) {
  const Problem bearings = make_problem(MeasurementModel::bearings, {nominal_slot(0), nominal_slot(1)}, nominal_slot(2));
  EXPECT_FALSE(crlb(bearings, nominal_slot(2), deg(0.1)).has_value());
  const Problem angles = make_problem(MeasurementModel::pair_angles, {nominal_slot(0), nominal_slot(1)}, nominal_slot(2));
  EXPECT_FALSE(crlb(angles, nominal_slot(2), deg(0.1)).has_value());
}

TEST(Crlb, ReceiverOnTheCircleThroughThreeEmittersIsUnobservable) {
  // FY01, FY03, FY05 and the receiver FY07 all sit on the 100 m circle: every pair angle is constant
  // along it (inscribed-angle theorem), so the Fisher information has rank 1.
  const Problem p = make_problem(MeasurementModel::pair_angles, {nominal_slot(1), nominal_slot(3), nominal_slot(5)},
                                 nominal_slot(7));
  EXPECT_LT(observability(p, nominal_slot(7)), 1e-12);
  EXPECT_FALSE(crlb(p, nominal_slot(7), deg(0.1)).has_value());
}

TEST(Crlb, BearingBoundEqualsThePositionBlockOfTheFullInverse) {
  // Eliminating the heading (the (1/N)(Σg)(Σg)ᵀ term) must equal inverting the 3x3 normal matrix.
  const Problem p = make_problem(MeasurementModel::bearings,
                                 {nominal_slot(0), nominal_slot(1), nominal_slot(4), nominal_slot(6)}, testing::table1_position(3));
  const Vec2 at = testing::table1_position(3);
  const double sigma = deg(0.2);
  const auto bound = crlb(p, at, sigma);
  ASSERT_TRUE(bound.has_value());
  const Eigen::Matrix3d full = (normal_matrix(p, at) / (sigma * sigma)).inverse();
  EXPECT_NEAR((bound->covariance - full.topLeftCorner<2, 2>()).norm(), 0.0, 1e-9 * bound->covariance.norm());
}

TEST(Crlb, PairAngleBoundScalesWithSigma) {
  const Problem p = make_problem(MeasurementModel::pair_angles, {nominal_slot(0), nominal_slot(1), nominal_slot(4)},
                                 nominal_slot(2));
  const double a = crlb(p, nominal_slot(2), deg(0.1))->rmse_m;
  const double b = crlb(p, nominal_slot(2), deg(0.2))->rmse_m;
  EXPECT_NEAR(b / a, 2.0, 1e-12);
}

}  // namespace
}  // namespace swarm::positioning
