#pragma once
// Plane geometry of bearings and inscribed angles. Small and inline: these sit in the inner loop of
// every solver.

#include "swarm/positioning/measurement.hpp"

#include <cmath>
#include <numbers>

namespace swarm::positioning {

// Wraps an angle to (-π, π].
inline double wrap_angle(double rad) {
  constexpr double pi = std::numbers::pi;
  // The common cases without std::remainder (dear in the network solver's inner loop), to the same
  // result: within (π, 3π) it is rad − 2π, which floating point computes exactly (Sterbenz).
  if (rad > -pi && rad <= pi) return rad;
  if (rad > pi && rad < 3.0 * pi) return rad - 2.0 * pi;
  if (rad <= -pi && rad > -3.0 * pi) return rad + 2.0 * pi;
  double w = std::remainder(rad, 2.0 * std::numbers::pi);
  return w <= -std::numbers::pi ? w + 2.0 * std::numbers::pi : w;
}

// Direction of the line from p to e in the formation frame.
inline double bearing_to(const Vec2& p, const Vec2& e) { return std::atan2(e.y() - p.y(), e.x() - p.x()); }

// ∂(bearing_to(p, e))/∂p = (sin θ, -cos θ) / |e - p|  (docs/problem.md's g_i).
inline Vec2 bearing_gradient(const Vec2& p, const Vec2& e) {
  const Vec2 d = e - p;
  return Vec2(d.y(), -d.x()) / d.squaredNorm();
}

// Unsigned angle in [0, π] between the lines from p to a and from p to b.
inline double subtended_angle(const Vec2& p, const Vec2& a, const Vec2& b) {
  return std::abs(wrap_angle(bearing_to(p, b) - bearing_to(p, a)));
}

// +90° rotation.
inline Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }

inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

struct Circle {
  Vec2 center;
  double radius;
};

// The inscribed-angle circle (seed §2.1.1, eqs. (1)-(2)): the points that see the chord a→b under the
// oriented angle `signed_angle` (from the line to a to the line to b, counter-clockwise positive) lie
// on the circle of radius |ab| / (2 |sin δ|) whose centre sits on the chord's perpendicular bisector
// at (|ab|/2)·cot δ from its midpoint. For a = FY00 at the origin, b = FY01 at (R, 0) and δ = α this
// is exactly eq. (1): centre (R1 sin α, R1 cos α) with R1 = R / (2 sin α), eq. (2). Eqs. (3)-(5) are
// the same construction for the chord FY01→FY0I of the hexagon.
inline Circle inscribed_angle_circle(const Vec2& a, const Vec2& b, double signed_angle) {
  const Vec2 chord = b - a;
  const double s = std::sin(signed_angle);
  const Vec2 center = 0.5 * (a + b) + (0.5 * std::cos(signed_angle) / s) * perp(chord);
  return Circle{center, chord.norm() / (2.0 * std::abs(s))};
}

}  // namespace swarm::positioning
