#include "swarm/positioning/locate.hpp"

#include "hypotheses.hpp"
#include "request.hpp"
#include "swarm/positioning/chi_square.hpp"
#include "swarm/positioning/crlb.hpp"

#include <Eigen/LU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace swarm::positioning {

std::string_view to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::invalid_angle: return "invalid_angle";
    case ErrorCode::invalid_input: return "invalid_input";
    case ErrorCode::unknown_emitter: return "unknown_emitter";
    case ErrorCode::too_few_emitters: return "too_few_emitters";
    case ErrorCode::coincident_emitters: return "coincident_emitters";
    case ErrorCode::degenerate_geometry: return "degenerate_geometry";
    case ErrorCode::no_convergence: return "no_convergence";
    case ErrorCode::ambiguous_position: return "ambiguous_position";
    case ErrorCode::ambiguous_assignment: return "ambiguous_assignment";
  }
  return "unknown";
}

std::string_view to_string(Method method) { return method == Method::ml ? "ml" : "closed_form"; }

namespace {

using detail::CompiledRequest;
using detail::Hypothesis;

// Below this reciprocal condition number of the Fisher information the fix is not observable.
constexpr double kMinObservability = 1e-10;

// One explanation of the measurements: an assignment of the anonymous signals and a position.
struct Explanation {
  Assignment assignment;
  Hypothesis hypothesis;
  double cost = 0.0;  // Σ (r/σ)²
};

std::string format_position(const Vec2& p) { return fmt::format("({:.3f}, {:.3f})", p.x(), p.y()); }

std::string format_assignment(const Assignment& a) {
  std::string s;
  for (const auto& [signal, id] : a) s += fmt::format("{}{}=FY{:02d}", s.empty() ? "" : " ", signal, id);
  return s;
}

double gate(int redundancy, const LocateOptions& options) {
  // With no redundancy every valid branch fits exactly; only rounding separates them.
  return redundancy > 0 ? chi_square_quantile(options.gate_probability, redundancy) : 1e-6;
}

// A fit counts as an explanation only if ML finished: a half-walked start is not a position.
bool fits(const Explanation& e, double threshold) { return e.hypothesis.converged && e.cost <= threshold; }

// All explanations whose ML finished, in cost order; the cheapest unfinished one if none did (it then
// fails as no_convergence).
std::vector<const Explanation*> finished(const std::vector<Explanation>& all) {
  std::vector<const Explanation*> out;
  for (const Explanation& e : all)
    if (e.hypothesis.converged) out.push_back(&e);
  if (out.empty()) out.push_back(&all.front());
  return out;
}

// The explanations that survive the prior: those within its disc, when any do. A prior only decides
// between fits; it never replaces the measurements.
std::vector<const Explanation*> apply_prior(const std::vector<const Explanation*>& pool, const std::optional<Prior>& prior) {
  if (!prior) return pool;
  std::vector<const Explanation*> inside;
  for (const Explanation* e : pool)
    if ((e->hypothesis.position - prior->position).norm() <= prior->radius_m) inside.push_back(e);
  if (inside.empty()) return pool;
  std::sort(inside.begin(), inside.end(), [&](const Explanation* a, const Explanation* b) {
    return (a->hypothesis.position - prior->position).norm() < (b->hypothesis.position - prior->position).norm();
  });
  return inside;
}

Result<Fix> make_fix(const Explanation& best, const CompiledRequest& compiled, const LocateRequest& request) {
  const Problem& problem = compiled.problem;
  const Hypothesis& h = best.hypothesis;
  if (!h.converged)
    return make_error(ErrorCode::no_convergence,
                      fmt::format("maximum likelihood did not converge in {} iterations (last position {})", h.iterations,
                                  format_position(h.position)));
  if (observability(problem, h.position) < kMinObservability)
    return make_error(ErrorCode::degenerate_geometry,
                      fmt::format("the fix at {} is not observable from these emitters (receiver on the circle "
                                  "through them, or all in line)",
                                  format_position(h.position)));
  Fix fix;
  fix.position = h.position;
  if (problem.model == MeasurementModel::bearings) fix.heading_rad = h.heading_rad;
  const int n = problem.parameter_count();
  const double var = compiled.sigma_rad * compiled.sigma_rad;
  const Eigen::MatrixXd inv = h.normal.topLeftCorner(n, n).inverse();
  fix.covariance = var * inv.topLeftCorner<2, 2>();
  if (request.sigma_rad) {
    if (const auto bound = crlb(problem, h.position, *request.sigma_rad)) fix.crlb_rmse_m = bound->rmse_m;
  }
  fix.residual_rad = std::sqrt(h.sum_squared / problem.measurement_count());
  fix.cost = best.cost;
  fix.iterations = h.iterations;
  fix.converged = h.converged;
  fix.method = h.method;
  fix.redundancy = problem.redundancy();
  fix.assignment = best.assignment;
  return fix;
}

Result<Fix> locate_known(const CompiledRequest& compiled, const LocateRequest& request) {
  const double threshold = gate(compiled.problem.redundancy(), request.options);
  auto set = detail::solve_hypotheses(compiled.problem, request.options, compiled.sigma_rad, threshold);
  if (!set) return set.error();
  // A branch whose two circles coincide means a whole arc of the circle through the emitters fits
  // the angles: any isolated solution found elsewhere would be a guess.
  if (set->continuum)
    return make_error(ErrorCode::degenerate_geometry,
                      "the measurements fit a whole arc of the circle through the emitters: the receiver lies on it");
  const double var = compiled.sigma_rad * compiled.sigma_rad;
  std::vector<Explanation> all;
  for (const Hypothesis& h : set->items) all.push_back({{}, h, h.sum_squared / var});

  std::vector<const Explanation*> consistent;
  for (const Explanation& e : all)
    if (fits(e, threshold)) consistent.push_back(&e);
  // Nothing fits within noise (1 in 1/(1 - gate_probability) rounds does by chance): fall back to the
  // finished fits, least-bad first; the prior still decides and the residual says how bad.
  if (consistent.empty()) consistent = finished(all);

  const auto pool = apply_prior(consistent, request.prior);
  if (pool.size() > 1) {
    std::string where;
    for (const Explanation* e : pool) where += (where.empty() ? "" : ", ") + format_position(e->hypothesis.position);
    return make_error(ErrorCode::ambiguous_position,
                      fmt::format("{} positions fit the measurements: {}; {}", pool.size(), where,
                                  request.prior ? "the prior's disc holds more than one" : "give a prior (the receiver's own slot)"));
  }
  return make_fix(*pool.front(), compiled, request);
}

// Calls visit(slots) for every injective choice of candidate slots for the signals.
template <class Visit>
void for_each_assignment(std::size_t signals, std::size_t candidates, Visit&& visit) {
  std::vector<std::size_t> slots(signals);
  std::vector<bool> taken(candidates, false);
  auto recurse = [&](auto&& self, std::size_t k) -> void {
    if (k == signals) {
      visit(slots);
      return;
    }
    for (std::size_t c = 0; c < candidates; ++c) {
      if (taken[c]) continue;
      taken[c] = true;
      slots[k] = c;
      self(self, k + 1);
      taken[c] = false;
    }
  };
  recurse(recurse, 0);
}

Result<Fix> locate_anonymous(CompiledRequest compiled, const LocateRequest& request) {
  const std::size_t known = compiled.known_ids.size();
  const std::size_t signals = compiled.signals.size();
  const std::size_t slots = compiled.candidates.size();
  double count = 1.0;
  for (std::size_t k = 0; k < signals; ++k) count *= static_cast<double>(slots - k);
  if (count > static_cast<double>(request.options.max_assignments))
    return make_error(ErrorCode::invalid_input,
                      fmt::format("{} signals over {} candidate slots is {} assignments, more than the limit of {}", signals,
                                  slots, count, request.options.max_assignments));

  const double var = compiled.sigma_rad * compiled.sigma_rad;
  const double threshold = gate(compiled.problem.redundancy(), request.options);
  const double tol = 1e-9 * detail::layout_scale(compiled.problem.emitters);
  std::vector<Explanation> all;
  std::size_t tried = 0;
  std::optional<Error> first_error;
  for_each_assignment(signals, slots, [&](const std::vector<std::size_t>& chosen) {
    Assignment assignment;
    for (std::size_t k = 0; k < signals; ++k) {
      const Emitter& slot = compiled.candidates[chosen[k]];
      compiled.problem.emitters[known + k] = slot.position;
      assignment[compiled.signals[k]] = slot.id;
    }
    ++tried;
    // A slot on top of a known emitter cannot be a separate signal.
    for (std::size_t k = 0; k < signals; ++k)
      for (std::size_t i = 0; i < known; ++i)
        if ((compiled.problem.emitters[known + k] - compiled.problem.emitters[i]).norm() <= tol) return;
    auto set = detail::solve_hypotheses(compiled.problem, request.options, compiled.sigma_rad, threshold,
                                        /*refine_cheapest=*/false);
    if (!set) {
      if (!first_error) first_error = set.error();
      return;
    }
    for (const Hypothesis& h : set->items) all.push_back({assignment, h, h.sum_squared / var});
  });
  if (all.empty()) {
    if (first_error) return *first_error;
    return make_error(ErrorCode::degenerate_geometry, "no assignment of the anonymous signals gives a fix");
  }
  std::sort(all.begin(), all.end(), [](const Explanation& a, const Explanation& b) { return a.cost < b.cost; });

  std::vector<const Explanation*> consistent;
  for (const Explanation& e : all)
    if (fits(e, threshold)) consistent.push_back(&e);
  const std::size_t consistent_assignments = [&] {
    std::vector<Assignment> distinct;
    for (const Explanation* e : consistent)
      if (std::find(distinct.begin(), distinct.end(), e->assignment) == distinct.end()) distinct.push_back(e->assignment);
    return distinct.size();
  }();
  if (consistent.empty()) consistent = finished(all);
  const auto pool = apply_prior(consistent, request.prior);
  const Explanation& best = *pool.front();

  // The runner-up is the best explanation with another assignment: a contender if it survived the
  // gate and the prior, otherwise only the measure of how clearly the best one won.
  const Explanation* contender = nullptr;
  for (const Explanation* e : pool)
    if (e->assignment != best.assignment) {
      contender = e;
      break;
    }
  const Explanation* runner_up = contender;
  if (!runner_up)
    for (const Explanation& e : all)
      if (e.assignment != best.assignment) {
        runner_up = &e;
        break;
      }

  if (contender) {
    return make_error(ErrorCode::ambiguous_assignment,
                      fmt::format("{} assignments fit the angles within noise: best {} at {} (cost {:.3g}), runner-up {} at "
                                  "{} (cost {:.3g}); {}",
                                  consistent_assignments, format_assignment(best.assignment),
                                  format_position(best.hypothesis.position), best.cost,
                                  format_assignment(contender->assignment), format_position(contender->hypothesis.position),
                                  contender->cost,
                                  request.prior ? "the prior does not separate them" : "a prior (the receiver's own slot) may"));
  }
  for (const Explanation* e : pool)
    if (e != &best && e->assignment == best.assignment)
      return make_error(ErrorCode::ambiguous_position,
                        fmt::format("assignment {} fits at {} and at {}; give a prior", format_assignment(best.assignment),
                                    format_position(best.hypothesis.position), format_position(e->hypothesis.position)));

  auto fix = make_fix(best, compiled, request);
  if (!fix) return fix;
  fix.value().assignments_tried = tried;
  fix.value().assignments_consistent = consistent_assignments;
  if (runner_up) {
    const int m = compiled.problem.measurement_count();
    fix.value().runner_up = Alternative{runner_up->assignment, runner_up->hypothesis.position,
                                        std::sqrt(runner_up->hypothesis.sum_squared / m), runner_up->cost,
                                        runner_up->cost <= threshold};
    fix.value().ambiguity_margin = runner_up->cost - best.cost;
  }
  return fix;
}

}  // namespace

Result<Fix> locate(const LocateRequest& request) {
  auto compiled = detail::compile_request(request);
  if (!compiled) return compiled.error();
  if (compiled->signals.empty()) return locate_known(*compiled, request);
  return locate_anonymous(std::move(compiled).value(), request);
}

}  // namespace swarm::positioning
