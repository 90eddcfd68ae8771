#include "swarm/positioning/closed_form.hpp"

#include "swarm/positioning/geometry.hpp"

#include <cmath>

namespace swarm::positioning {
namespace {

// Solves for the second intersection of two circles that both pass through e_r. The circles are
// given by their centres. Returns false when the intersection is not unique.
bool intersect_through(const Vec2& e_r, const Vec2& c1, const Vec2& c2, ClosedFormKind kind, Vec2& out) {
  const Vec2 u = c1 - e_r;
  const Vec2 v = c2 - e_r;
  const double scale = u.norm() * v.norm();
  const double det = cross(u, v);
  // Both circles pass through e_r; parallel centre offsets mean the same circle (the receiver lies on
  // the circle through all three emitters) or tangency at e_r: no fix.
  if (!(std::abs(det) > 1e-12 * scale)) return false;
  if (kind == ClosedFormKind::inversion) {
    // 2 u·q = 1, 2 v·q = 1 (Cramer's rule), then X = e_r + q / |q|².
    const Vec2 q(0.5 * (v.y() - u.y()) / det, 0.5 * (u.x() - v.x()) / det);
    out = e_r + q / q.squaredNorm();
  } else {
    // Mirror e_r in the line of centres (seed: the two circles of eqs. (1) and (3) meet at FY0J).
    const Vec2 d = c2 - c1;
    const Vec2 foot = c1 + ((e_r - c1).dot(d) / d.squaredNorm()) * d;
    out = 2.0 * foot - e_r;
  }
  return std::isfinite(out.x()) && std::isfinite(out.y());
}

}  // namespace

bool choose_triple(const Problem& problem, Triple& out) {
  const int n = static_cast<int>(problem.emitters.size());
  if (problem.model == MeasurementModel::bearings) {
    // Any three distinct emitters: bearing differences give oriented angles to the reference.
    int idx[3];
    double rad[3];
    int found = 0;
    for (const IndexedBearing& b : problem.bearings) {
      bool seen = false;
      for (int k = 0; k < found; ++k) seen = seen || idx[k] == b.emitter;
      if (seen) continue;
      idx[found] = b.emitter;
      rad[found] = b.rad;
      if (++found == 3) break;
    }
    if (found < 3) return false;
    // Body-frame bearings increase counter-clockwise, so β_j - β_r is the oriented angle r→j.
    out = Triple{idx[0], idx[1], idx[2], wrap_angle(rad[1] - rad[0]), wrap_angle(rad[2] - rad[0]), true};
    return true;
  }
  for (int r = 0; r < n; ++r) {
    int first = -1;
    double first_angle = 0.0;
    for (const IndexedAngle& m : problem.angles) {
      if (m.a != r && m.b != r) continue;
      const int other = m.a == r ? m.b : m.a;
      if (first < 0) {
        first = other;
        first_angle = m.rad;
      } else if (other != first) {
        out = Triple{r, first, other, first_angle, m.rad, false};
        return true;
      }
    }
  }
  return false;
}

Candidates closed_form_candidates(const Problem& problem, const Triple& t, ClosedFormKind kind) {
  Candidates result;
  const Vec2& er = problem.emitters[t.reference];
  const Vec2& e1 = problem.emitters[t.first];
  const Vec2& e2 = problem.emitters[t.second];
  const int sides = t.signed_angles ? 1 : 2;
  for (int s1 = 0; s1 < sides; ++s1) {
    for (int s2 = 0; s2 < sides; ++s2) {
      const double d1 = s1 == 0 ? t.first_angle : -t.first_angle;
      const double d2 = s2 == 0 ? t.second_angle : -t.second_angle;
      const Circle c1 = inscribed_angle_circle(er, e1, d1);
      const Circle c2 = inscribed_angle_circle(er, e2, d2);
      Vec2 p;
      if (intersect_through(er, c1.center, c2.center, kind, p)) {
        result.position[result.count++] = p;
      } else if (std::isfinite(c1.radius)) {
        result.singular_circle[result.singular_count++] = c1;
      }
    }
  }
  return result;
}

}  // namespace swarm::positioning
