#include "hypotheses.hpp"

#include "request.hpp"
#include "swarm/positioning/closed_form.hpp"
#include "swarm/positioning/ml.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>

namespace swarm::positioning::detail {

Result<HypothesisSet> solve_hypotheses(const Problem& problem, const LocateOptions& options, double sigma_rad, double gate,
                                       bool refine_cheapest) {
  Triple triple;
  if (!choose_triple(problem, triple))
    return make_error(ErrorCode::too_few_emitters,
                      "no closed form: need three emitters with two angles sharing one of them");
  const Candidates candidates = closed_form_candidates(problem, triple, options.closed_form);
  HypothesisSet set;
  const double var_rad = sigma_rad * sigma_rad;
  // A branch whose circles coincide: if points of that circle fit every measurement, the receiver
  // could be anywhere on an arc of it, and any isolated solution found elsewhere would be a guess.
  for (int c = 0; c < candidates.singular_count && !set.continuum; ++c) {
    const Circle& circle = candidates.singular_circle[c];
    constexpr int samples = 24;
    for (int k = 0; k < samples && !set.continuum; ++k) {
      const double a = 2.0 * 3.141592653589793 * (k + 0.5) / samples;
      const Vec2 p = circle.center + circle.radius * Vec2(std::cos(a), std::sin(a));
      const double psi = problem.model == MeasurementModel::bearings ? best_heading(problem, p) : 0.0;
      set.continuum = sum_squared_residuals(problem, p, psi) / var_rad <= gate;
    }
  }
  const bool refine_fit = options.refine && problem.redundancy() > 0;
  const double tol = 1e-6 * layout_scale(problem.emitters);
  const double var = sigma_rad * sigma_rad;
  std::array<double, 4> start_cost{};
  double cheapest = std::numeric_limits<double>::infinity();
  for (int c = 0; c < candidates.count; ++c) {
    const Vec2& p = candidates.position[c];
    const double psi = problem.model == MeasurementModel::bearings ? best_heading(problem, p) : 0.0;
    start_cost[c] = sum_squared_residuals(problem, p, psi) / var;
    if (std::isfinite(start_cost[c])) cheapest = std::min(cheapest, start_cost[c]);
  }
  const double admit = options.candidate_gate_factor * gate;
  for (int c = 0; c < candidates.count; ++c) {
    const bool promising = start_cost[c] <= admit;
    const bool fallback = !promising && start_cost[c] == cheapest && cheapest > admit;
    if (!promising && !fallback) continue;
    Hypothesis h;
    if (refine_fit && (promising || refine_cheapest)) {
      MlOptions ml;
      ml.max_iterations = options.max_iterations;
      const MlFit fit = refine(problem, candidates.position[c], ml);
      h = Hypothesis{fit.position, fit.heading_rad, fit.sum_squared, fit.normal, fit.iterations, fit.converged, Method::ml};
    } else {
      h.position = candidates.position[c];
      h.heading_rad = problem.model == MeasurementModel::bearings ? best_heading(problem, h.position) : 0.0;
      h.sum_squared = sum_squared_residuals(problem, h.position, h.heading_rad);
      h.normal = normal_matrix(problem, h.position);
    }
    if (!std::isfinite(h.sum_squared) || !std::isfinite(h.position.x()) || !std::isfinite(h.position.y())) continue;
    // Near an emitter its bearing turns arbitrary, so a fit there can match any angle involving it:
    // a spurious minimum of the bearing singularity, and physically a collision. Not a position.
    const double keep_out = std::max(tol, options.min_emitter_distance_m);
    bool on_emitter = false;
    for (const Vec2& e : problem.emitters) on_emitter = on_emitter || (e - h.position).norm() < keep_out;
    if (on_emitter) continue;
    auto same = std::find_if(set.items.begin(), set.items.end(),
                             [&](const Hypothesis& o) { return (o.position - h.position).norm() <= tol; });
    if (same == set.items.end()) {
      set.items.push_back(h);
    } else if (h.sum_squared < same->sum_squared) {
      *same = h;
    }
  }
  std::sort(set.items.begin(), set.items.end(),
            [](const Hypothesis& a, const Hypothesis& b) { return a.sum_squared < b.sum_squared; });
  if (set.items.empty())
    return make_error(ErrorCode::degenerate_geometry,
                      "no unique intersection of the inscribed-angle circles: the receiver lies on (or near) the "
                      "circle through the emitters, or sees two of them in line");
  return set;
}

}  // namespace swarm::positioning::detail
