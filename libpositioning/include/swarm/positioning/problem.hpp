#pragma once
// The solver's view of one fix: emitter positions by index and measurements by index. locate()
// builds it from ids after validation; closed forms, maximum likelihood and the CRLB all work on it.

#include "swarm/positioning/measurement.hpp"

#include <vector>

namespace swarm::positioning {

struct IndexedAngle {
  int a;
  int b;
  double rad;  // unsigned, in (0, π)
};

struct IndexedBearing {
  int emitter;
  double rad;  // body frame
};

struct Problem {
  MeasurementModel model = MeasurementModel::pair_angles;
  std::vector<Vec2> emitters;           // believed positions, by index
  std::vector<IndexedAngle> angles;     // model == pair_angles
  std::vector<IndexedBearing> bearings; // model == bearings

  [[nodiscard]] int measurement_count() const {
    return static_cast<int>(model == MeasurementModel::pair_angles ? angles.size() : bearings.size());
  }
  // x, y, and the unknown heading for bearings.
  [[nodiscard]] int parameter_count() const { return model == MeasurementModel::bearings ? 3 : 2; }
  [[nodiscard]] int redundancy() const { return measurement_count() - parameter_count(); }
};

// Noise-free measurements of a receiver at p (heading_rad for bearings): the forward model, used by
// tests, benchmarks and the simulator.
Problem make_problem(MeasurementModel model, const std::vector<Vec2>& emitters, const Vec2& p,
                     double heading_rad = 0.0);

// Measurement residuals (measured - predicted) at position p and heading psi. Bearings are wrapped.
double residual(const Problem& problem, int i, const Vec2& p, double psi);

// Sum of squared residuals (rad²).
double sum_squared_residuals(const Problem& problem, const Vec2& p, double psi);

// Heading that best explains the bearings from p (circular mean of θ_i(p) - β_i).
double best_heading(const Problem& problem, const Vec2& p);

}  // namespace swarm::positioning
