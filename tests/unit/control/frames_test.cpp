// Seed eqs. (18)-(19): rotations, round trips, and known values.
#include "swarm/control/frames.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <numbers>

namespace swarm::control {
namespace {

constexpr double pi = std::numbers::pi;

TEST(Frames, BodyFromFormationIsARotation) {
  for (const auto& [r, p, y] : {std::tuple{0.1, -0.2, 0.3}, {0.0, 0.0, 2.5}, {-0.4, 0.3, -1.0}}) {
    const Eigen::Matrix3d m = body_from_formation(r, p, y);
    EXPECT_NEAR((m * m.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(m.determinant(), 1.0, 1e-12);
    const Eigen::Vector3d v(3, -1, 2);
    EXPECT_NEAR((formation_from_body(r, p, y) * (m * v) - v).norm(), 0.0, 1e-12) << "round trip";
  }
}

TEST(Frames, PureYawTurnsTheBodyCounterClockwise) {
  // Heading 90°: the formation's +y axis is the body's +x (straight ahead).
  const Eigen::Vector3d ahead = body_from_formation(0, 0, pi / 2) * Eigen::Vector3d(0, 1, 0);
  EXPECT_NEAR((ahead - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(Frames, PurePitchTiltsTheNose) {
  // Pitch θ: the first row is (cos θ, 0, -sin θ) (seed eq. (18) with φ = ψ = 0).
  const Eigen::Matrix3d m = body_from_formation(0, 0.3, 0);
  EXPECT_NEAR(m(0, 0), std::cos(0.3), 1e-12);
  EXPECT_NEAR(m(0, 2), -std::sin(0.3), 1e-12);
  EXPECT_NEAR(m(1, 1), 1.0, 1e-12);
}

TEST(Frames, FormationFromGroundIsARotationAlongTheTrack) {
  const Eigen::Matrix3d m = formation_from_ground(0.7, 0.2);
  EXPECT_NEAR((m * m.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(m.determinant(), 1.0, 1e-12);
  // Level flight along azimuth φ: the ground direction of the track is the formation's +x.
  const Eigen::Vector3d track(std::cos(0.7), std::sin(0.7), 0);
  EXPECT_NEAR((formation_from_ground(0.7, 0.0) * track - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(Frames, PlanarRoundTripThroughTheLeadersFrame) {
  const Eigen::Vector2d leader(120, -40), p(95, 10);
  for (double az : {0.0, 1.1, -2.9}) {
    const Eigen::Vector2d f = to_formation(p, leader, az);
    EXPECT_NEAR((to_ground(f, leader, az) - p).norm(), 0.0, 1e-12);
    EXPECT_NEAR(f.norm(), (p - leader).norm(), 1e-12);
  }
  // Heading north (90°): a drone 10 m east of the leader is 10 m to its right (formation -y).
  EXPECT_NEAR((to_formation(Eigen::Vector2d(10, 0), Eigen::Vector2d(0, 0), pi / 2) - Eigen::Vector2d(0, -10)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace swarm::control
