#pragma once
// The CUMCM 2022 B reference geometry (docs/problem.md): nominal slots and the Table 1 initial positions.

#include "swarm/positioning/measurement.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace swarm::testing {

using positioning::Vec2;

inline double deg(double d) { return d * std::numbers::pi / 180.0; }

inline Vec2 polar(double rho, double theta_deg) { return Vec2(rho * std::cos(deg(theta_deg)), rho * std::sin(deg(theta_deg))); }

// FY00 at the centre, FY01..FY09 at 40°·(k-1) on the 100 m circle.
inline Vec2 nominal_slot(int k) { return k == 0 ? Vec2::Zero() : polar(100.0, 40.0 * (k - 1)); }

// Table 1: (ρ m, θ °) for FY00..FY09.
inline Vec2 table1_position(int k) {
  static constexpr std::array<double, 10> rho{0, 100, 98, 112, 105, 98, 112, 105, 98, 112};
  static constexpr std::array<double, 10> theta{0, 0, 40.10, 80.21, 119.75, 159.86, 199.96, 240.07, 280.17, 320.28};
  return polar(rho[k], theta[k]);
}

}  // namespace swarm::testing
