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
  double least_check = 0.0;  // min_j S_jj of the retained angles: 0 for one no relation checks
};

// A retained angle the parity relations barely involve (S_jj below this) could carry a fault unseen:
// an exclusion that leaves one is not accepted.
constexpr double kMinCheck = 0.05;

// Fits the directions of the emitters the retained angles name (the first one fixed) and returns
// Σ (r/σ)²; nullopt when they do not determine the directions (an emitter cut off by the exclusion).
std::optional<DirectionFit> fit_directions(const std::vector<IndexedAngle>& angles, const std::vector<bool>& keep,
                                           const std::vector<double>& guess, double sigma_rad, double p_fa) {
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
  auto cost = [&](const std::vector<double>& dir) {
    double s = 0.0;
    for (std::size_t i = 0; i < angles.size(); ++i)
      if (keep[i]) {
        const double r = angles[i].rad - std::abs(wrap_angle(dir[angles[i].b] - dir[angles[i].a]));
        s += r * r;
      }
    return s;
  };
  // Gauss-Newton from one start: the cost and the directions it ends at (none: singular normals).
  using Descent = std::optional<std::pair<double, std::vector<double>>>;
  auto descend = [&](std::vector<double> d) -> Descent {
    double current = cost(d);
    for (int it = 0, done = 0; it < 30 && !done; ++it) {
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
      if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return Descent();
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
          done = current - c <= 1e-14 * std::max(current, 1e-300) || step.norm() * scale < 1e-13;  // at the minimum to rounding
          d = std::move(next);
          current = c;
        }
      }
      if (!taken) break;
    }
    return Descent(std::make_pair(current, d));
  };
  // Starts: the guess, and the directions the angles themselves give from each emitter taken as the
  // reference, every sign pattern (a start from the angles alone does not depend on the beliefs, and
  // one of the references is free of any single fault).
  std::vector<std::vector<double>> starts{guess};
  const std::vector<int> emitters(named.begin(), named.end());
  if (emitters.size() <= 6)
    for (int ref : emitters) {
      std::vector<double> theta(guess.size(), -1.0);
      for (std::size_t i = 0; i < angles.size(); ++i) {
        if (!keep[i]) continue;
        if (angles[i].a == ref) theta[static_cast<std::size_t>(angles[i].b)] = angles[i].rad;
        if (angles[i].b == ref) theta[static_cast<std::size_t>(angles[i].a)] = angles[i].rad;
      }
      std::vector<int> others;
      for (int e : emitters)
        if (e != ref && theta[static_cast<std::size_t>(e)] >= 0) others.push_back(e);
      if (others.size() + 1 != emitters.size() || others.empty()) continue;
      // The first other emitter's sign is the mirror image's: fixed.
      for (unsigned mask = 0; mask < (1u << (others.size() - 1)); ++mask) {
        std::vector<double> d = guess;
        d[static_cast<std::size_t>(ref)] = 0.0;
        for (std::size_t k = 0; k < others.size(); ++k) {
          const double sign = k == 0 || !(mask & (1u << (k - 1))) ? 1.0 : -1.0;
          d[static_cast<std::size_t>(others[k])] = sign * theta[static_cast<std::size_t>(others[k])];
        }
        starts.push_back(std::move(d));
      }
    }
  Descent best;
  const double pass = chi_square_quantile(1.0 - p_fa, dof) * sigma_rad * sigma_rad;
  for (const auto& start : starts) {
    auto fit = descend(start);
    if (!fit) continue;
    if (!best || fit->first < best->first) best = std::move(fit);
    // A start that fits within noise needs no other (the guess's, nearly always when nothing is wrong).
    if (best->first <= pass) break;
  }
  if (!best) return std::nullopt;
  const std::vector<double>& d = best->second;
  // S_jj = 1 − a_jᵀ(JᵀJ)⁻¹a_j at the fit.
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(m, cols);
  int row = 0;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    if (!keep[i]) continue;
    const double sign = wrap_angle(d[angles[i].b] - d[angles[i].a]) < 0 ? -1.0 : 1.0;
    const int ca = column[static_cast<std::size_t>(angles[i].a)], cb = column[static_cast<std::size_t>(angles[i].b)];
    if (cb >= 0) j(row, cb) = sign;
    if (ca >= 0) j(row, ca) = -sign;
    ++row;
  }
  const Eigen::MatrixXd h = j * (j.transpose() * j).ldlt().solve(j.transpose());
  double least = 1.0;
  for (int k = 0; k < m; ++k) least = std::min(least, 1.0 - h(k, k));
  return DirectionFit{best->first / (sigma_rad * sigma_rad), dof, least};
}

}  // namespace

ParityScreen screen_pair_angles(const std::vector<IndexedAngle>& angles, const std::vector<double>& directions, double sigma_rad,
                                double p_fa, int max_excluded) {
  ParityScreen out;
  const std::size_t n = angles.size();
  std::vector<bool> keep(n, true);
  const auto all = fit_directions(angles, keep, directions, sigma_rad, p_fa);
  if (!all) return out;  // no parity relation to test: nothing can be said
  out.statistic = all->statistic;
  out.dof = all->dof;
  if (all->statistic <= chi_square_quantile(1.0 - p_fa, all->dof)) return out;
  out.consistent = false;
  // Leave-k-out, fewest first: every subset of size k (as a bitmask over at most 64 angles).
  if (n > 20) return out;  // C(n, 2) fits would be too many; the joint solve's gate is left
  for (int k = 1; k <= max_excluded; ++k) {
    std::optional<ParityScreen> best;
    int passing = 0;
    std::vector<int> pick(static_cast<std::size_t>(k));
    auto visit = [&](auto&& self, int start, int depth) -> void {
      if (depth == k) {
        std::fill(keep.begin(), keep.end(), true);
        for (int i : pick) keep[static_cast<std::size_t>(i)] = false;
        const auto fit = fit_directions(angles, keep, directions, sigma_rad, p_fa);
        if (!fit || fit->least_check < kMinCheck || fit->statistic > chi_square_quantile(1.0 - p_fa, fit->dof)) return;
        ++passing;
        if (!best || fit->statistic < best->statistic) best = ParityScreen{pick, true, fit->statistic, fit->dof};
        return;
      }
      for (int i = start; i < static_cast<int>(n); ++i) {
        pick[static_cast<std::size_t>(depth)] = i;
        self(self, i + 1, depth + 1);
      }
    };
    visit(visit, 0, 0);
    // Two different exclusions that both explain the angles (unsigned angles admit mirrored
    // direction sets): which angles are faulty is not known, so none is trusted.
    if (passing > 1) return out;
    if (best) return *best;
  }
  return out;
}

}  // namespace swarm::positioning
