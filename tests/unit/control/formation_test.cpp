// Formation specs: slot coordinates and numbering as docs/problem.md gives them.
#include "swarm/control/formation.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarm::control {
namespace {

TEST(Formation, CircleHasFy00AtTheCentreAndFy01OnPlusX) {
  const Formation f = Formation::circle(100.0, 9);
  ASSERT_EQ(f.size(), 10u);
  EXPECT_EQ(f.origin_id(), 0);
  EXPECT_EQ(f.axis_id(), 1);
  EXPECT_NEAR((*f.slot(1) - Vec2(100, 0)).norm(), 0.0, 1e-12);
  // FY04 at 120°.
  EXPECT_NEAR((*f.slot(4) - Vec2(100 * std::cos(2.0943951023931953), 100 * std::sin(2.0943951023931953))).norm(), 0.0, 1e-9);
  EXPECT_NEAR(f.spacing_m(), 2 * 100 * std::sin(3.141592653589793 / 9), 1e-9);
}

TEST(Formation, ConeMatchesProblemMdCoordinates) {
  const Formation f = Formation::cone(5, 50.0);
  ASSERT_EQ(f.size(), 15u);
  EXPECT_EQ(f.origin_id(), 13);
  EXPECT_EQ(f.axis_id(), 1);
  EXPECT_NEAR((*f.slot(1) - Vec2(173.205, 0)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((*f.slot(2) - Vec2(129.904, 25)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((*f.slot(3) - Vec2(129.904, -25)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((*f.slot(5) - Vec2(86.603, 0)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((*f.slot(7) - Vec2(43.301, 75)).norm(), 0.0, 1e-3);
  EXPECT_NEAR((*f.slot(11) - Vec2(0, 100)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((*f.slot(13) - Vec2(0, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((*f.slot(15) - Vec2(0, -100)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(f.spacing_m(), 50.0, 1e-9);
}

TEST(Formation, HexagonCellIsSixAroundTheCentre) {
  const Formation f = Formation::hexagon(50.0);
  ASSERT_EQ(f.size(), 7u);
  for (int k = 1; k <= 6; ++k) EXPECT_NEAR(f.slot(k)->norm(), 50.0, 1e-9);
  EXPECT_NEAR((*f.slot(1) - *f.slot(2)).norm(), 50.0, 1e-9) << "side equals radius";
  EXPECT_EQ(f.describe(), "hexagon cell, side 50 m");
}

TEST(Formation, SlotListPicksOriginNearestZeroAndAxisNearestOrigin) {
  const Formation f = Formation::from_slots({{5, Vec2(30, 0)}, {2, Vec2(1, 1)}, {9, Vec2(0, 80)}, {4, Vec2(-60, 5)}});
  EXPECT_EQ(f.origin_id(), 2);
  EXPECT_EQ(f.axis_id(), 5);
  EXPECT_FALSE(f.slot(7).has_value());
}

}  // namespace
}  // namespace swarm::control
