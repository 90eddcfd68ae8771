// A drone whose belief is wrong (it was moved on an undetected fault) is not rejected for ever: two
// integrity-ok fixes in a row that agree with each other and contradict the belief re-acquire it.
#include "swarm/control/adjustment.hpp"

#include <gtest/gtest.h>

namespace swarm::control {
namespace {

RoundEstimates one_fix(int round, int drone, const positioning::Vec2& at, double pl,
                       positioning::IntegrityState state = positioning::IntegrityState::ok) {
  RoundEstimates r;
  r.round = round;
  DroneFix f;
  f.estimate.drone = drone;
  f.estimate.position = at;
  f.estimate.covariance = 0.01 * Eigen::Matrix2d::Identity();
  f.estimate.protection_level_m = pl;
  f.estimate.integrity = state;
  r.fixes.push_back(f);
  return r;
}

TEST(Reacquisition, TwoAgreeingFixesAgainstTheBeliefReacquireTheDrone) {
  AdjustmentController c(Formation::circle(100, 9), AdjustmentConfig{});
  const positioning::Vec2 slot = *c.formation().slot(4);
  const positioning::Vec2 truth = slot + positioning::Vec2(60, 0);  // far beyond the plausible radius
  const RoundOutcome first = c.apply(one_fix(2, 4, truth + positioning::Vec2(0.2, 0), 1.0));
  EXPECT_EQ(first.rejected.at("implausible_fix"), 1);
  EXPECT_TRUE(first.commands.empty());
  const RoundOutcome second = c.apply(one_fix(3, 4, truth, 1.0));
  EXPECT_EQ(second.reacquired, std::vector<int>{4});
  ASSERT_EQ(second.commands.size(), 1u);
  EXPECT_LT((truth + second.commands[0].displacement - slot).norm(), 1e-9) << "commanded back onto its slot";
}

TEST(Reacquisition, FixesThatDisagreeWithEachOtherAreRejectedAsBefore) {
  AdjustmentController c(Formation::circle(100, 9), AdjustmentConfig{});
  const positioning::Vec2 slot = *c.formation().slot(4);
  c.apply(one_fix(2, 4, slot + positioning::Vec2(60, 0), 1.0));
  const RoundOutcome second = c.apply(one_fix(3, 4, slot + positioning::Vec2(0, -60), 1.0));
  EXPECT_TRUE(second.reacquired.empty());
  EXPECT_EQ(second.rejected.at("implausible_fix"), 1);
  EXPECT_TRUE(second.commands.empty());
}

TEST(Reacquisition, AnEstimateThatIsNotOkMovesNobody) {
  AdjustmentController c(Formation::circle(100, 9), AdjustmentConfig{});
  const positioning::Vec2 slot = *c.formation().slot(4);
  const RoundOutcome u = c.apply(one_fix(2, 4, slot + positioning::Vec2(3, 0), 9.0, positioning::IntegrityState::unavailable));
  EXPECT_EQ(u.unavailable, 1);
  EXPECT_TRUE(u.commands.empty());
  const RoundOutcome a = c.apply(one_fix(3, 4, slot + positioning::Vec2(3, 0), 0.5, positioning::IntegrityState::alert));
  EXPECT_EQ(a.alerts, 1);
  EXPECT_TRUE(a.commands.empty());
  EXPECT_EQ(a.assessed.size(), 1u);
}

}  // namespace
}  // namespace swarm::control
