#include "swarm/positioning/problem.hpp"

#include "swarm/positioning/geometry.hpp"

#include <cmath>

namespace swarm::positioning {

Problem make_problem(MeasurementModel model, const std::vector<Vec2>& emitters, const Vec2& p, double heading_rad) {
  Problem problem;
  problem.model = model;
  problem.emitters = emitters;
  const int n = static_cast<int>(emitters.size());
  if (model == MeasurementModel::pair_angles) {
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b)
        problem.angles.push_back({a, b, subtended_angle(p, emitters[a], emitters[b])});
  } else {
    for (int e = 0; e < n; ++e)
      problem.bearings.push_back({e, wrap_angle(bearing_to(p, emitters[e]) - heading_rad)});
  }
  return problem;
}

double residual(const Problem& problem, int i, const Vec2& p, double psi) {
  if (problem.model == MeasurementModel::pair_angles) {
    const IndexedAngle& m = problem.angles[i];
    return m.rad - subtended_angle(p, problem.emitters[m.a], problem.emitters[m.b]);
  }
  const IndexedBearing& m = problem.bearings[i];
  return wrap_angle(m.rad - (bearing_to(p, problem.emitters[m.emitter]) - psi));
}

double sum_squared_residuals(const Problem& problem, const Vec2& p, double psi) {
  double sum = 0.0;
  for (int i = 0, n = problem.measurement_count(); i < n; ++i) {
    const double r = residual(problem, i, p, psi);
    sum += r * r;
  }
  return sum;
}

double best_heading(const Problem& problem, const Vec2& p) {
  double s = 0.0, c = 0.0;
  for (const IndexedBearing& m : problem.bearings) {
    const double d = bearing_to(p, problem.emitters[m.emitter]) - m.rad;
    s += std::sin(d);
    c += std::cos(d);
  }
  return std::atan2(s, c);
}

}  // namespace swarm::positioning
