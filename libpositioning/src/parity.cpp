#include "swarm/positioning/parity.hpp"

#include "swarm/positioning/chi_square.hpp"
#include "swarm/positioning/geometry.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

namespace swarm::positioning {
namespace {

struct DirectionFit {
  double statistic = 0.0;
  int dof = 0;
};

// Fits the directions of the emitters the retained angles name (the first one fixed) and returns
// Σ (r/σ)²; nullopt when they do not determine the directions (an emitter cut off by the exclusion).
std::optional<DirectionFit> fit_directions(const std::vector<IndexedAngle>& angles, const std::vector<bool>& keep,
                                           const std::vector<double>& guess, double sigma_rad) {
  std::set<int> named;
  int m = 0;
  for (std::size_t i = 0; i < angles.size(); ++i)
    if (keep[i]) {
      named.insert(angles[i].a);
      named.insert(angles[i].b);
      ++m;
    }
  if (named.size() < 2) return std::nullopt;
  // Unknowns: every named emitter's direction but the first's.
  std::vector<int> column(guess.size(), -1);
  int cols = 0;
  const int fixed = *named.begin();
  for (int e : named)
    if (e != fixed) column[static_cast<std::size_t>(e)] = cols++;
  const int dof = m - cols;
  if (dof < 1) return std::nullopt;
  std::vector<double> d = guess;
  auto cost = [&](const std::vector<double>& dir) {
    double s = 0.0;
    for (std::size_t i = 0; i < angles.size(); ++i)
      if (keep[i]) {
        const double r = angles[i].rad - std::abs(wrap_angle(dir[angles[i].b] - dir[angles[i].a]));
        s += r * r;
      }
    return s;
  };
  double current = cost(d);
  for (int it = 0; it < 30; ++it) {
    Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(cols, cols);
    Eigen::VectorXd jtr = Eigen::VectorXd::Zero(cols);
    for (std::size_t i = 0; i < angles.size(); ++i) {
      if (!keep[i]) continue;
      const double delta = wrap_angle(d[angles[i].b] - d[angles[i].a]);
      const double sign = delta < 0 ? -1.0 : 1.0;
      const double r = angles[i].rad - std::abs(delta);
      const int ca = column[static_cast<std::size_t>(angles[i].a)], cb = column[static_cast<std::size_t>(angles[i].b)];
      // ∂|δ|/∂d_b = sign, ∂|δ|/∂d_a = −sign.
      if (cb >= 0) jtr(cb) += sign * r;
      if (ca >= 0) jtr(ca) -= sign * r;
      if (cb >= 0) jtj(cb, cb) += 1.0;
      if (ca >= 0) jtj(ca, ca) += 1.0;
      if (ca >= 0 && cb >= 0) {
        jtj(ca, cb) -= 1.0;
        jtj(cb, ca) -= 1.0;
      }
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(jtj);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return std::nullopt;
    const Eigen::VectorXd step = ldlt.solve(jtr);
    // Halve a step that does not lower the cost (the |·| kink at 0 and π).
    double scale = 1.0;
    bool taken = false;
    for (int h = 0; h < 6 && !taken; ++h, scale *= 0.5) {
      std::vector<double> next = d;
      for (std::size_t e = 0; e < d.size(); ++e)
        if (column[e] >= 0) next[e] += scale * step(column[e]);
      const double c = cost(next);
      if (c <= current) {
        taken = true;
        const bool small = current - c <= 1e-14 * std::max(current, 1e-300) || step.norm() * scale < 1e-13;
        d = std::move(next);
        current = c;
        if (small) it = 30;
      }
    }
    if (!taken) break;
  }
  return DirectionFit{current / (sigma_rad * sigma_rad), dof};
}

}  // namespace

ParityScreen screen_pair_angles(const std::vector<IndexedAngle>& angles, const std::vector<double>& directions, double sigma_rad,
                                double p_fa, int max_excluded) {
  ParityScreen out;
  const std::size_t n = angles.size();
  std::vector<bool> keep(n, true);
  const auto all = fit_directions(angles, keep, directions, sigma_rad);
  if (!all) return out;  // no parity relation to test: nothing can be said
  out.statistic = all->statistic;
  out.dof = all->dof;
  if (all->statistic <= chi_square_quantile(1.0 - p_fa, all->dof)) return out;
  out.consistent = false;
  // Leave-k-out, fewest first: every subset of size k (as a bitmask over at most 64 angles).
  if (n > 20) return out;  // C(n, 2) fits would be too many; the joint solve's gate is left
  for (int k = 1; k <= max_excluded; ++k) {
    std::optional<ParityScreen> best;
    std::vector<int> pick(static_cast<std::size_t>(k));
    auto visit = [&](auto&& self, int start, int depth) -> void {
      if (depth == k) {
        std::fill(keep.begin(), keep.end(), true);
        for (int i : pick) keep[static_cast<std::size_t>(i)] = false;
        const auto fit = fit_directions(angles, keep, directions, sigma_rad);
        if (!fit || fit->statistic > chi_square_quantile(1.0 - p_fa, fit->dof)) return;
        if (!best || fit->statistic < best->statistic) best = ParityScreen{pick, true, fit->statistic, fit->dof};
        return;
      }
      for (int i = start; i < static_cast<int>(n); ++i) {
        pick[static_cast<std::size_t>(depth)] = i;
        self(self, i + 1, depth + 1);
      }
    };
    visit(visit, 0, 0);
    if (best) return *best;
  }
  return out;
}

}  // namespace swarm::positioning
