#include "swarm/positioning/network.hpp"

#include "damping.hpp"
#include "swarm/positioning/geometry.hpp"
#include "swarm/positioning/integrity.hpp"
#include "swarm/positioning/selected_inverse.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/Sparse>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <thread>

namespace swarm::positioning {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using SparseMatrix = Eigen::SparseMatrix<double>;

struct Layout {
  std::vector<int> node_col;     // first column of a free node, -1 for anchors
  std::vector<int> heading_col;  // per observation, its heading's column (bearings)
  int cols = 0;
};

bool anchored(const NetworkProblem& p, int node) { return node < static_cast<int>(p.anchored.size()) && p.anchored[node]; }

// The columns in a fill-reducing order, found on the graph of the unknowns (a node's two columns and
// an observation's heading are one vertex each; two vertices are adjacent when one observation or
// one information block involves both) instead of on the normal matrix's columns: the factor then
// needs no permutation of its own (PreorderedLdlt), and the graph ordered has about a quarter of the
// matrix's entries (docs/results/2026-12-22-solver-benchmarks.md).
std::vector<int> fill_reducing_order(const NetworkProblem& p, bool bearings) {
  const int n = static_cast<int>(p.nodes.size());
  const int v = n + (bearings ? static_cast<int>(p.observations.size()) : 0);
  auto free_node = [&](int i) { return !anchored(p, i); };
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<std::size_t>(v) + 8 * p.observations.size() + p.information.blocks.size());
  for (int k = 0; k < v; ++k) t.emplace_back(k, k, 1.0);
  std::set<std::vector<int>> emitter_sets;  // a round's receivers share their emitters: their cliques once
  for (std::size_t o = 0; o < p.observations.size(); ++o) {
    const NetworkObservation& ob = p.observations[o];
    const int r = ob.receiver, h = n + static_cast<int>(o);
    for (int e : ob.emitters) {
      if (free_node(r) && free_node(e)) t.emplace_back(std::max(r, e), std::min(r, e), 1.0);
      if (bearings && free_node(e)) t.emplace_back(h, e, 1.0);
    }
    if (bearings && free_node(r)) t.emplace_back(h, r, 1.0);
    std::vector<int> set;
    for (int e : ob.emitters)
      if (free_node(e)) set.push_back(e);
    std::sort(set.begin(), set.end());
    if (set.size() > 1 && emitter_sets.insert(set).second)
      for (std::size_t a = 0; a < set.size(); ++a)
        for (std::size_t b = 0; b < a; ++b) t.emplace_back(set[a], set[b], 1.0);
  }
  for (const InformationBlock& b : p.information.blocks)
    if (b.row != b.col && free_node(b.row) && free_node(b.col)) t.emplace_back(std::max(b.row, b.col), std::min(b.row, b.col), 1.0);
  SparseMatrix lower(v, v);
  lower.setFromTriplets(t.begin(), t.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int>()(lower.selfadjointView<Eigen::Lower>(), perm);
  return {perm.indices().data(), perm.indices().data() + perm.indices().size()};  // position → vertex
}

// `ordered`: the columns in fill_reducing_order (for the solves that factorise), else node by node.
Layout layout(const NetworkProblem& p, bool ordered = false) {
  Layout l;
  const bool bearings = p.model == MeasurementModel::bearings;
  const int n = static_cast<int>(p.nodes.size());
  l.node_col.assign(p.nodes.size(), -1);
  l.heading_col.assign(bearings ? p.observations.size() : 0, -1);
  auto place = [&](int vertex) {
    if (vertex >= n) {
      l.heading_col[vertex - n] = l.cols++;
      return;
    }
    if (anchored(p, vertex)) return;
    l.node_col[vertex] = l.cols;
    l.cols += 2;
  };
  if (ordered) {
    for (int vertex : fill_reducing_order(p, bearings)) place(vertex);
  } else {
    for (int vertex = 0; vertex < n + static_cast<int>(l.heading_col.size()); ++vertex) place(vertex);
  }
  return l;
}

struct State {
  std::vector<Vec2> nodes;
  std::vector<double> headings;
};

// σ² P⁻¹ of a node's prior in cost units (rad²), zero without one.
Eigen::Matrix2d prior_information(const NetworkProblem& p, std::size_t node) {
  if (node >= p.prior_covariance.size() || !(p.prior_covariance[node].trace() > 0.0)) return Eigen::Matrix2d::Zero();
  const Eigen::Matrix2d regular = p.prior_covariance[node] + 1e-12 * Eigen::Matrix2d::Identity();
  return p.sigma_rad * p.sigma_rad * regular.inverse();
}

// Normal equations JᵀJ Δ = Jᵀr at a state (J = ∂prediction/∂params, r = measured - predicted).
// The matrix comes as contributions (row, column, value), in an order that depends only on the
// problem: collected as triplets to assemble it, or, once its pattern is known (Pattern), added at
// each one's slot of the pattern's values, without assembling again.
struct Normal {
  std::vector<Eigen::Triplet<double>> triplets;
  bool structural = false;                // also the zero entries (the pattern must not depend on the state)
  const std::vector<int>* slots = nullptr;  // set: contributions go to `values`
  std::vector<double> values;
  std::size_t next = 0;
  VectorXd rhs;
  double sum_squared = 0.0;
  int measurements = 0;

  void add(int r, int c, double v) {
    if (slots) values[(*slots)[next++]] += v;
    else if (v != 0.0 || structural) triplets.emplace_back(r, c, v);
  }
};

// One observation's share of the normal equations, in its local parameters: receiver (x, y), each
// emitter (x, y), then the heading for bearings. `cols` maps them to columns (-1: anchored).
struct LocalSystem {
  std::vector<int> cols;
  MatrixXd normal;
  VectorXd rhs;
  double sum_squared = 0.0;
  int measurements = 0;
  std::vector<double> residuals;  // per measurement, in the observation's order
  // With keep_rows: each measurement's Jacobian row as (local column, value) entries.
  bool keep_rows = false;
  std::vector<std::vector<std::pair<int, double>>> rows;
};

// Scratch of local_system, reused across observations: each emitter's bearing and its gradient
// from the receiver.
struct LocalScratch {
  std::vector<double> bearing;
  std::vector<Vec2> gradient;
};

void local_system(const NetworkProblem& p, const Layout& l, const State& s, std::size_t o, LocalSystem& out, LocalScratch& scratch) {
  const bool bearings = p.model == MeasurementModel::bearings;
  const NetworkObservation& ob = p.observations[o];
  out.cols.clear();
  auto add_node = [&](int node) {
    const int c = l.node_col[node];
    out.cols.push_back(c);
    out.cols.push_back(c < 0 ? -1 : c + 1);
  };
  add_node(ob.receiver);
  for (int e : ob.emitters) add_node(e);
  if (bearings) out.cols.push_back(l.heading_col[o]);
  const int n = static_cast<int>(out.cols.size());
  out.normal.setZero(n, n);
  out.rhs.setZero(n);
  out.sum_squared = 0.0;
  out.measurements = 0;
  out.residuals.clear();
  out.rows.clear();
  const Vec2 rp = s.nodes[ob.receiver] + ob.receiver_offset;
  // One atan2 per emitter, not two per pair angle (the solver's hottest line at 1000 drones).
  const std::size_t k = ob.emitters.size();
  scratch.bearing.resize(k);
  scratch.gradient.resize(k);
  for (std::size_t e = 0; e < k; ++e) {
    const Vec2 at = s.nodes[ob.emitters[e]] + ob.emitter_offsets[e];
    scratch.bearing[e] = bearing_to(rp, at);
    scratch.gradient[e] = bearing_gradient(rp, at);
  }
  // A measurement's Jacobian row has at most six non-zero entries, at columns known from the
  // measurement: added to the local normal equations as they are (scanning a dense row for them
  // would visit every column for every measurement).
  struct Entry {
    int col;
    double value;
  };
  std::array<Entry, 6> row{};
  int count = 0;
  auto put = [&](int col, const Vec2& v) {
    row[count++] = {col, v.x()};
    row[count++] = {col + 1, v.y()};
  };
  auto flush = [&](double r) {
    if (out.keep_rows) {
      out.rows.emplace_back();
      for (int a = 0; a < count; ++a) out.rows.back().emplace_back(row[a].col, row[a].value);
    }
    for (int a = 0; a < count; ++a) {
      out.rhs(row[a].col) += row[a].value * r;
      for (int b = 0; b < count; ++b) out.normal(row[a].col, row[b].col) += row[a].value * row[b].value;
    }
    count = 0;
    out.sum_squared += r * r;
    ++out.measurements;
    out.residuals.push_back(r);
  };
  if (bearings) {
    for (const IndexedBearing& m : ob.bearings) {
      const Vec2& g = scratch.gradient[m.emitter];
      put(0, g);                   // ∂θ/∂p = g
      put(2 + 2 * m.emitter, -g);  // ∂θ/∂e = -g
      row[count++] = {n - 1, -1.0};  // β = θ - ψ
      flush(wrap_angle(m.rad - (scratch.bearing[m.emitter] - s.headings[o])));
    }
  } else {
    for (const IndexedAngle& m : ob.angles) {
      const double d = wrap_angle(scratch.bearing[m.b] - scratch.bearing[m.a]);
      const double sign = d < 0 ? -1.0 : 1.0;
      const Vec2& ga = scratch.gradient[m.a];
      const Vec2& gb = scratch.gradient[m.b];
      put(0, sign * (gb - ga));
      put(2 + 2 * m.b, -sign * gb);
      put(2 + 2 * m.a, sign * ga);
      flush(m.rad - std::abs(d));
    }
  }
}

// The information prior's cost xᵀΛx − 2ηᵀx + c, its curvature Λ and descent direction η − Λx.
void add_information(const NetworkProblem& p, const Layout& l, const State& s, Normal& out, bool with_rhs) {
  const InformationPrior& prior = p.information;
  if (prior.empty()) return;
  double cost = prior.constant;
  std::vector<Vec2> lambda_x(p.nodes.size(), Vec2::Zero());
  for (const InformationBlock& b : prior.blocks) {
    const int r = l.node_col[b.row], c = l.node_col[b.col];
    if (r < 0 || c < 0) continue;  // check() refuses this; defensive
    for (int a = 0; a < 2; ++a)
      for (int k = 0; k < 2; ++k) out.add(r + a, c + k, b.value(a, k));
    lambda_x[b.row] += b.value * s.nodes[b.col];
  }
  for (std::size_t i = 0; i < p.nodes.size(); ++i) {
    const int c = l.node_col[i];
    if (c < 0) continue;
    const Vec2 eta = i < prior.eta.size() ? prior.eta[i] : Vec2::Zero();
    cost += s.nodes[i].dot(lambda_x[i]) - 2.0 * eta.dot(s.nodes[i]);
    if (with_rhs) out.rhs.segment<2>(c) += eta - lambda_x[i];
  }
  out.sum_squared += cost;
  out.measurements += prior.measurements;
}

void accumulate(const NetworkProblem& p, const Layout& l, const State& s, Normal& out, bool with_rhs = true) {
  out.triplets.clear();
  out.next = 0;
  if (out.slots) std::fill(out.values.begin(), out.values.end(), 0.0);
  out.rhs = VectorXd::Zero(l.cols);
  out.sum_squared = 0.0;
  out.measurements = 0;
  LocalSystem local;
  LocalScratch scratch;
  for (std::size_t o = 0; o < p.observations.size(); ++o) {
    local_system(p, l, s, o, local, scratch);
    out.sum_squared += local.sum_squared;
    out.measurements += local.measurements;
    const int n = static_cast<int>(local.cols.size());
    for (int a = 0; a < n; ++a) {
      if (local.cols[a] < 0) continue;
      if (with_rhs) out.rhs(local.cols[a]) += local.rhs(a);
      for (int b = 0; b < n; ++b)
        if (local.cols[b] >= 0) out.add(local.cols[a], local.cols[b], local.normal(a, b));
    }
  }
  for (std::size_t i = 0; i < p.nodes.size(); ++i) {
    const int c = l.node_col[i];
    if (c < 0) continue;
    const Eigen::Matrix2d w = prior_information(p, i);
    if (w.isZero(0.0)) continue;
    const Vec2 d = p.nodes[i] - s.nodes[i];
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) out.add(c + a, c + b, w(a, b));
    out.rhs.segment<2>(c) += w * d;
    out.sum_squared += d.dot(w * d);
  }
  add_information(p, l, s, out, with_rhs);
}

SparseMatrix assemble(const Normal& n, int cols) {
  SparseMatrix m(cols, cols);
  m.setFromTriplets(n.triplets.begin(), n.triplets.end());
  return m;
}

// Each column regularised relative to its own curvature, so metres and radians mix; directions the
// data leave free then have an enormous variance instead of none.
SparseMatrix regularised(const SparseMatrix& jtj, int cols) {
  SparseMatrix reg = jtj;
  for (int k = 0; k < cols; ++k) reg.coeffRef(k, k) += 1e-10 * std::max(jtj.coeff(k, k), 1e-300);
  return reg;
}

// The state a solution describes (a heading per observation, zero for pair angles).
State state_of(const NetworkProblem& p, const NetworkSolution& solution) {
  State s;
  s.nodes = solution.nodes;
  s.headings = solution.headings;
  s.headings.resize(p.observations.size(), 0.0);
  return s;
}

// The normal matrix's pattern is fixed by the problem (which nodes each observation and prior block
// ties), not by the state: assembled once per solve, with every diagonal entry, then each
// linearisation writes its values in place and the factorisation's ordering is computed once. (At
// 1000 drones the solver spent a third of its time sorting triplets, copying matrices and ordering
// them again every Levenberg-Marquardt iteration.)
struct Pattern {
  SparseMatrix matrix;        // the pattern (its values: a Normal's, once take() copied them)
  std::vector<int> slots;     // per contribution of accumulate(), its index in the values
  std::vector<int> diagonal;  // per column, the index of its diagonal entry

  // From a `structural` accumulation.
  Pattern(Normal& structural, int cols) {
    const std::size_t contributions = structural.triplets.size();
    for (int k = 0; k < cols; ++k) structural.triplets.emplace_back(k, k, 0.0);
    matrix.resize(cols, cols);
    matrix.setFromTriplets(structural.triplets.begin(), structural.triplets.end());  // sorted, compressed
    structural.triplets.resize(contributions);
    auto slot = [&](int r, int c) {
      const int* begin = matrix.innerIndexPtr() + matrix.outerIndexPtr()[c];
      const int* end = matrix.innerIndexPtr() + matrix.outerIndexPtr()[c + 1];
      return static_cast<int>(std::lower_bound(begin, end, r) - matrix.innerIndexPtr());
    };
    slots.reserve(contributions);
    for (const auto& t : structural.triplets) slots.push_back(slot(t.row(), t.col()));
    for (int k = 0; k < cols; ++k) diagonal.push_back(slot(k, k));
  }
  [[nodiscard]] double diag(const Normal& n, int k) const { return n.values[diagonal[k]]; }
  void take(const Normal& n) { std::copy(n.values.begin(), n.values.end(), matrix.valuePtr()); }
};

// σ² blocks of the inverse normal matrix for the free nodes. Directions the data leave free are
// regularised (relative 1e-9), which makes their variance enormous; `determined` reports them.
// `analysed`: an LDLT whose ordering was computed on `jtj`'s pattern (with every diagonal entry).
// Returns the selected inverse it used (nullopt: nothing free, or not factorisable).
std::optional<SelectedInverse> covariances(const NetworkProblem& p, const Layout& l, const SparseMatrix& jtj, NetworkSolution& out,
                                           PreorderedLdlt* analysed = nullptr) {
  const std::size_t nn = p.nodes.size();
  out.covariance.assign(nn, Eigen::Matrix2d::Zero());
  out.determined.assign(nn, false);
  if (l.cols == 0) {
    for (std::size_t i = 0; i < nn; ++i) out.determined[i] = true;
    return std::nullopt;
  }
  const SparseMatrix reg = regularised(jtj, l.cols);
  PreorderedLdlt fresh;
  PreorderedLdlt& ldlt = analysed ? *analysed : fresh;
  if (analysed) ldlt.factorize(reg);
  else ldlt.compute(reg);
  // Only each node's 2×2 block of the inverse is wanted: selected inversion of the factor.
  std::optional<SelectedInverse> inverse;
  if (ldlt.info() == Eigen::Success) inverse.emplace(ldlt);
  const double var = p.sigma_rad * p.sigma_rad;
  std::vector<bool> touched(nn, false);
  for (const NetworkObservation& ob : p.observations) {
    touched[ob.receiver] = true;
    for (int e : ob.emitters) touched[e] = true;
  }
  for (const InformationBlock& b : p.information.blocks) touched[b.row] = touched[b.col] = true;
  for (std::size_t i = 0; i < nn; ++i) {
    const int c = l.node_col[i];
    if (c < 0) {
      out.determined[i] = true;
      continue;
    }
    // From the selected inverse; a node whose two columns the pattern does not tie (no observation
    // touches it) by two solves of the factor.
    std::optional<Eigen::Matrix2d> block = inverse ? inverse->block(c) : std::nullopt;
    if (!block && ldlt.info() == Eigen::Success) {
      block.emplace();
      for (int k = 0; k < 2; ++k) {
        VectorXd unit = VectorXd::Zero(l.cols);
        unit(c + k) = 1.0;
        const VectorXd col = ldlt.solve(unit);
        (*block)(0, k) = col(c);
        (*block)(1, k) = col(c + 1);
      }
    }
    out.covariance[i] = block ? Eigen::Matrix2d(var * *block) : Eigen::Matrix2d::Constant(std::numeric_limits<double>::quiet_NaN());
    // Free: the other unknowns inflate this node's variance more than 10⁶-fold over what its own
    // curvature alone would give (a direction the data leave to the regularisation).
    const double own = var / std::max(std::min(jtj.coeff(c, c), jtj.coeff(c + 1, c + 1)), 1e-300);
    const bool has_prior = !prior_information(p, i).isZero(0.0);
    out.determined[i] = (touched[i] || has_prior) && ldlt.info() == Eigen::Success && out.covariance[i].trace() < 1e6 * own;
  }
  return inverse;
}

// Each measurement's leverage aⱼᵀ(JᵀJ)⁻¹aⱼ from the selected inverse: every pair of unknowns one
// observation involves lies on its pattern.
void leverages(const NetworkProblem& p, const Layout& l, const State& s, const SelectedInverse& inverse, NetworkSolution& out) {
  out.leverage.assign(p.observations.size(), {});
  LocalSystem local;
  local.keep_rows = true;
  LocalScratch scratch;
  for (std::size_t o = 0; o < p.observations.size(); ++o) {
    local_system(p, l, s, o, local, scratch);
    for (const auto& row : local.rows) {
      double h = 0.0;
      bool known = true;
      for (const auto& [ca, va] : row)
        for (const auto& [cb, vb] : row) {
          if (local.cols[ca] < 0 || local.cols[cb] < 0) continue;
          const auto z = inverse.at(local.cols[ca], local.cols[cb]);
          if (!z) known = false;
          else h += va * vb * *z;
        }
      out.leverage[o].push_back(known ? h : 0.0);
    }
  }
}

std::optional<Error> check(const NetworkProblem& p) {
  if (p.anchored.size() != p.nodes.size())
    return make_error(ErrorCode::invalid_input, "network: one anchored flag per node is required");
  for (const NetworkObservation& ob : p.observations) {
    if (ob.emitter_offsets.size() != ob.emitters.size())
      return make_error(ErrorCode::invalid_input, "network: one offset per emitter is required");
    const int n = static_cast<int>(p.nodes.size());
    if (ob.receiver < 0 || ob.receiver >= n) return make_error(ErrorCode::unknown_emitter, "network: receiver node out of range");
    for (int e : ob.emitters)
      if (e < 0 || e >= n || e == ob.receiver) return make_error(ErrorCode::unknown_emitter, "network: emitter node out of range");
    // Measurements index the observation's emitters: an index past them would be read out of bounds.
    const int k = static_cast<int>(ob.emitters.size());
    auto in_range = [k](int i) { return i >= 0 && i < k; };
    for (const IndexedAngle& a : ob.angles)
      if (!in_range(a.a) || !in_range(a.b) || a.a == a.b)
        return make_error(ErrorCode::invalid_input, "network: a pair angle names an emitter the observation does not list");
    for (const IndexedBearing& b : ob.bearings)
      if (!in_range(b.emitter)) return make_error(ErrorCode::invalid_input, "network: a bearing names an emitter the observation does not list");
  }
  const int nodes = static_cast<int>(p.nodes.size());
  for (const InformationBlock& b : p.information.blocks) {
    if (b.row < 0 || b.row >= nodes || b.col < 0 || b.col >= nodes)
      return make_error(ErrorCode::invalid_input, "network: an information block names a node out of range");
    if (p.anchored[b.row] || p.anchored[b.col]) return make_error(ErrorCode::invalid_input, "network: an information block names an anchored node");
    if (!b.value.allFinite()) return make_error(ErrorCode::invalid_input, "network: an information block is not finite");
  }
  if (!p.information.eta.empty() && static_cast<int>(p.information.eta.size()) != nodes)
    return make_error(ErrorCode::invalid_input, "network: the information vector needs one entry per node");
  if (std::count(p.anchored.begin(), p.anchored.end(), true) < 2) {
    bool priors = true;
    for (std::size_t i = 0; i < p.nodes.size(); ++i)
      if (!p.anchored[i]) priors = priors && !prior_information(p, i).isZero(0.0);
    if (!priors)
      return make_error(ErrorCode::too_few_emitters,
                        "network: two trusted nodes are needed to fix rotation and scale (or priors on all others)");
  }
  return std::nullopt;
}

State start_state(const NetworkProblem& p) {
  State s;
  s.nodes = p.nodes;
  for (const NetworkObservation& ob : p.observations) {
    if (p.model != MeasurementModel::bearings) {
      s.headings.push_back(0.0);
      continue;
    }
    // Circular mean of θ - β at the start.
    double sn = 0, cs = 0;
    const Vec2 rp = p.nodes[ob.receiver] + ob.receiver_offset;
    for (const IndexedBearing& m : ob.bearings) {
      const double d = bearing_to(rp, p.nodes[ob.emitters[m.emitter]] + ob.emitter_offsets[m.emitter]) - m.rad;
      sn += std::sin(d);
      cs += std::cos(d);
    }
    s.headings.push_back(std::atan2(sn, cs));
  }
  return s;
}

}  // namespace

Result<NetworkSolution> solve_network(const NetworkProblem& p, const MlOptions& options) {
  if (auto e = check(p)) return *e;
  const Layout l = layout(p, true);
  State s = start_state(p);
  Normal normal;
  normal.structural = true;
  accumulate(p, l, s, normal);
  Pattern pattern(normal, l.cols);
  normal.values.assign(pattern.matrix.valuePtr(), pattern.matrix.valuePtr() + pattern.matrix.nonZeros());
  normal.slots = &pattern.slots;
  normal.triplets = {};
  Normal trial = normal;
  NetworkSolution out;
  // τ = 1e-6: Madsen, Nielsen & Tingleff's choice for a start believed good (every start here is a
  // belief, a fix or a slot near the answer); 1e-3 spends the first iterations only undamping
  // (docs/results/2026-12-22-solver-benchmarks.md).
  detail::GainDamping damping(1e-6);
  PreorderedLdlt ldlt;
  SparseMatrix damped = pattern.matrix;
  if (l.cols > 0) ldlt.analyzePattern(damped);
  // Converged also when the residual is (numerically) orthogonal to every parameter's column: then no
  // step can reduce the cost, whatever the conditioning (Ceres calls this the gradient tolerance).
  auto stationary = [&](const Normal& n) {
    if (n.sum_squared <= 1e-28 * std::max(1, n.measurements)) return true;
    for (int k = 0; k < l.cols; ++k) {
      const double d = pattern.diag(n, k);
      if (d > 0 && std::abs(n.rhs(k)) > 1e-10 * std::sqrt(d * n.sum_squared)) return false;
    }
    return true;
  };
  State next = s;
  VectorXd damping_diagonal(l.cols);  // λD, D the accepted state's curvature per column
  for (int it = 0; it < options.max_iterations && l.cols > 0; ++it) {
    if (stationary(normal)) {
      out.converged = true;
      break;
    }
    std::copy(normal.values.begin(), normal.values.end(), damped.valuePtr());
    for (int k = 0; k < l.cols; ++k) {
      damping_diagonal(k) = damping.lambda() * std::max(pattern.diag(normal, k), 1e-12);
      damped.valuePtr()[pattern.diagonal[k]] += damping_diagonal(k);
    }
    ldlt.factorize(damped);
    if (ldlt.info() != Eigen::Success) return make_error(ErrorCode::degenerate_geometry, "network: normal equations not factorisable");
    const VectorXd delta = ldlt.solve(normal.rhs);
    // The linear model's cost decrease, δᵀ(Jᵀr + λDδ) (from (JᵀJ + λD)δ = Jᵀr): ρ compares it with the real one.
    const double predicted = delta.dot(normal.rhs) + delta.dot(damping_diagonal.cwiseProduct(delta));
    // At the minimum to rounding: the step promises less than the cost's own rounding (with an
    // information prior, xᵀΛx − 2ηᵀx + c cancels large terms: at 1000 drones the cost of a state
    // scatters by 1e-9 of itself, and without this test a solve ends in rejected steps promising 1e-14).
    if (predicted <= 1e-12 * normal.sum_squared) {
      out.converged = true;
      break;
    }
    next = s;
    double step_sq = 0.0, scale_sq = 0.0;
    for (std::size_t i = 0; i < p.nodes.size(); ++i) {
      const int c = l.node_col[i];
      if (c < 0) continue;
      next.nodes[i] += delta.segment<2>(c);
      step_sq += delta.segment<2>(c).squaredNorm();
      scale_sq += s.nodes[i].squaredNorm();
    }
    if (p.model == MeasurementModel::bearings)
      for (std::size_t o = 0; o < p.observations.size(); ++o) next.headings[o] += delta(l.heading_col[o]);
    ++out.iterations;
    const double tol = options.step_tolerance * (std::sqrt(scale_sq) + options.step_tolerance);
    const bool small_step = std::sqrt(step_sq) <= tol;
    accumulate(p, l, next, trial);
    const bool improved = std::isfinite(trial.sum_squared) && trial.sum_squared <= normal.sum_squared;
    const double rho = predicted > 0 ? (normal.sum_squared - trial.sum_squared) / predicted : 0.0;
    if (improved) {
      std::swap(s, next);
      std::swap(normal, trial);
    }
    const auto step = damping.after(improved, rho, small_step);
    if (step == detail::Damping::Next::converged) out.converged = true;
    if (step != detail::Damping::Next::iterate) break;
  }
  if (l.cols == 0) out.converged = true;
  out.nodes = s.nodes;
  for (double h : s.headings) out.headings.push_back(wrap_angle(h));
  out.sum_squared = normal.sum_squared;
  out.measurements = normal.measurements;
  out.parameters = l.cols + p.information.parameters;
  pattern.take(normal);  // the accepted state's matrix, for its covariances
  if (const auto inverse = covariances(p, l, pattern.matrix, out, l.cols > 0 ? &ldlt : nullptr)) leverages(p, l, s, *inverse, out);
  if (!out.converged)
    return make_error(ErrorCode::no_convergence, fmt::format("network: no convergence in {} iterations", out.iterations));
  return out;
}

Result<InformationPrior> linearize_network(const NetworkProblem& p, const std::vector<Vec2>& at) {
  if (auto e = check(p)) return *e;
  if (!at.empty() && at.size() != p.nodes.size()) return make_error(ErrorCode::invalid_input, "network: one linearisation point per node is required");
  // A copy only to move the nodes (the policy calls this once per candidate set, at the problem's own).
  std::optional<NetworkProblem> moved;
  if (!at.empty()) {
    moved.emplace(p);
    moved->nodes = at;
  }
  const NetworkProblem& q = moved ? *moved : p;
  const Layout l = layout(q);
  const State s = start_state(q);  // headings at their best fit for these positions
  const bool bearings = q.model == MeasurementModel::bearings;
  // Per node pair, Σ over observations of the (heading-marginalised) local normal blocks.
  // Collected in observation order, then sorted (stably: each pair's sum keeps that order) and merged,
  // cheaper than summing in a tree (~25 k blocks at 1000 drones).
  struct Contribution {
    int row, col;
    Eigen::Matrix2d value;
  };
  std::vector<Contribution> contributions;
  std::vector<Vec2> gradient(q.nodes.size(), Vec2::Zero());
  InformationPrior out;
  LocalSystem local;
  LocalScratch scratch;
  for (std::size_t o = 0; o < q.observations.size(); ++o) {
    local_system(q, l, s, o, local, scratch);
    const NetworkObservation& ob = q.observations[o];
    out.constant += local.sum_squared;
    out.measurements += local.measurements;
    const int n = static_cast<int>(local.cols.size()) - (bearings ? 1 : 0);
    MatrixXd a = local.normal.topLeftCorner(n, n);
    VectorXd g = local.rhs.head(n);
    if (bearings) {
      ++out.parameters;
      const double hh = local.normal(n, n);
      if (hh > 0) {
        const VectorXd xh = local.normal.col(n).head(n);
        a -= xh * xh.transpose() / hh;
        g -= xh * (local.rhs(n) / hh);
        out.constant -= local.rhs(n) * local.rhs(n) / hh;  // the heading's own best fit
      }
    }
    auto node_of = [&](int k) { return k == 0 ? ob.receiver : ob.emitters[k - 1]; };
    for (int i = 0; i < n / 2; ++i) {
      if (local.cols[2 * i] < 0) continue;
      gradient[node_of(i)] += g.segment<2>(2 * i);
      for (int j = 0; j < n / 2; ++j) {
        if (local.cols[2 * j] < 0) continue;
        contributions.push_back({node_of(i), node_of(j), a.block<2, 2>(2 * i, 2 * j)});
      }
    }
  }
  // Cost of the linearised rounds at x: |r₀ − J(x − x₀)|² = xᵀΛx − 2(Λx₀ + g)ᵀx + r₀ᵀr₀ + 2gᵀx₀ + x₀ᵀΛx₀.
  out.eta.assign(q.nodes.size(), Vec2::Zero());
  std::vector<Vec2> lambda_x0(q.nodes.size(), Vec2::Zero());
  std::stable_sort(contributions.begin(), contributions.end(),
                   [](const Contribution& x, const Contribution& y) { return x.row != y.row ? x.row < y.row : x.col < y.col; });
  for (const Contribution& c : contributions) {
    if (!out.blocks.empty() && out.blocks.back().row == c.row && out.blocks.back().col == c.col) out.blocks.back().value += c.value;
    else out.blocks.push_back({c.row, c.col, c.value});
  }
  for (const InformationBlock& b : out.blocks) lambda_x0[b.row] += b.value * q.nodes[b.col];
  for (std::size_t i = 0; i < q.nodes.size(); ++i) {
    out.eta[i] = lambda_x0[i] + gradient[i];
    out.constant += 2.0 * gradient[i].dot(q.nodes[i]) + q.nodes[i].dot(lambda_x0[i]);
  }
  return out;
}

std::vector<std::vector<double>> network_residuals(const NetworkProblem& p, const NetworkSolution& solution) {
  std::vector<std::vector<double>> out;
  if (solution.nodes.size() != p.nodes.size()) return out;
  const Layout l = layout(p);
  const State s = state_of(p, solution);
  LocalSystem local;
  LocalScratch scratch;
  for (std::size_t o = 0; o < p.observations.size(); ++o) {
    local_system(p, l, s, o, local, scratch);
    out.push_back(local.residuals);
  }
  return out;
}

std::vector<std::vector<double>> network_normalized_residuals(const NetworkProblem& p, const NetworkSolution& solution) {
  std::vector<std::vector<double>> out = network_residuals(p, solution);
  for (std::size_t o = 0; o < out.size(); ++o)
    for (std::size_t k = 0; k < out[o].size(); ++k) {
      const double h = o < solution.leverage.size() && k < solution.leverage[o].size() ? solution.leverage[o][k] : 0.0;
      const double s_jj = 1.0 - h;
      out[o][k] = s_jj > 1e-9 ? out[o][k] / (p.sigma_rad * std::sqrt(s_jj)) : 0.0;
    }
  return out;
}

Result<std::vector<FaultSensitivity>> network_sensitivities(const NetworkProblem& p, const NetworkSolution& solution) {
  if (auto e = check(p)) return *e;
  if (solution.nodes.size() != p.nodes.size()) return make_error(ErrorCode::invalid_input, "network: the solution is not of this problem");
  const Layout l = layout(p, true);
  const State s = state_of(p, solution);
  int measured = 0;
  for (const NetworkObservation& ob : p.observations) measured += static_cast<int>(ob.angles.size() + ob.bearings.size());
  std::vector<FaultSensitivity> out(p.nodes.size());
  for (std::size_t i = 0; i < p.nodes.size(); ++i) {
    out[i].covariance = i < solution.covariance.size() ? solution.covariance[i] : Eigen::Matrix2d::Zero();
    out[i].measurements = measured;
    out[i].dof = solution.measurements - solution.parameters;
  }
  if (l.cols == 0) return out;
  Normal normal;
  accumulate(p, l, s, normal, /*with_rhs=*/false);
  PreorderedLdlt ldlt;
  ldlt.compute(regularised(assemble(normal, l.cols), l.cols));
  if (ldlt.info() != Eigen::Success) return make_error(ErrorCode::degenerate_geometry, "network: normal equations not factorisable");
  // A unit error on measurement j moves node i by Xᵢᵀaⱼ, Xᵢ = (JᵀJ)⁻¹Eᵢ the inverse's two columns of
  // that node, and shifts its normalised residual by √S_jj/σ (S_jj = 1 − aⱼᵀ(JᵀJ)⁻¹aⱼ). Every
  // measurement of the window counts, not only those a node takes part in: a fault also moves a node
  // through the emitters it shares, by too much to leave out. Two solves per node (in groups) instead
  // of one per measurement: a window has ~18 measurements per node.
  // Dual faults (integrity.hpp): every pair of one observation's measurements, whose cross-leverage
  // aⱼᵀ(JᵀJ)⁻¹aₖ the selected inverse holds (an observation's unknowns are pairwise on its pattern).
  const SelectedInverse inverse(ldlt);
  const double sigma_sq = p.sigma_rad * p.sigma_rad;
  const double negligible_sq = 1e-18;  // m²: a move below a nanometre is none
  const double inf = std::numeric_limits<double>::infinity();
  struct Row {
    std::vector<std::pair<int, double>> entries;  // (column, value) of a Jacobian row, or a combination of two
    double scale_sq;                              // squared metres of Hslope per squared unit of Xᵢᵀa (∞: unseen)
  };
  struct Vertex {
    int j, k;  // measurements of the observation
    double fj, fk;  // the fault on each at this vertex of the pair's undetected parallelogram
  };
  struct Observation {
    std::vector<Row> rows;          // its measurements, then the pairs' unseen combinations
    std::size_t measured = 0;       // how many of `rows` are measurements
    std::vector<Vertex> vertices;   // of the pairs, each an error of |fⱼuⱼ + fₖuₖ|
    double vertex_bound = 0.0;      // max |fⱼ| + |fₖ|: |fⱼuⱼ + fₖuₖ| ≤ that · max|u|
  };
  auto cross = [&](const Row& a, const Row& b) {
    double h = 0.0;
    for (const auto& [ca, va] : a.entries)
      for (const auto& [cb, vb] : b.entries)
        if (const auto z = inverse.at(ca, cb)) h += va * vb * *z;
    return h;
  };
  auto combined = [&](const Row& a, const Row& b, const Eigen::Vector2d& f) {
    Row r{a.entries, inf};
    for (auto& e : r.entries) e.second *= f(0);
    for (const auto& [c, v] : b.entries) r.entries.emplace_back(c, f(1) * v);
    return r;
  };
  std::vector<Observation> observations;
  observations.reserve(p.observations.size());
  LocalSystem local;
  local.keep_rows = true;
  LocalScratch scratch;
  for (std::size_t o = 0; o < p.observations.size(); ++o) {
    local_system(p, l, s, o, local, scratch);
    Observation ob;
    std::vector<double> s_jj;
    for (const auto& row : local.rows) {
      Row r;
      for (const auto& [c, v] : row)
        if (local.cols[c] >= 0) r.entries.emplace_back(local.cols[c], v);
      if (r.entries.empty()) continue;
      s_jj.push_back(1.0 - cross(r, r));
      r.scale_sq = s_jj.back() > 1e-12 ? sigma_sq / s_jj.back() : inf;
      ob.rows.push_back(std::move(r));
    }
    ob.measured = ob.rows.size();
    for (std::size_t j = 0; j < ob.measured; ++j)
      for (std::size_t k = j + 1; k < ob.measured; ++k) {
        Eigen::Matrix2d s_ff;
        const double s_jk = -cross(ob.rows[j], ob.rows[k]);
        s_ff << s_jj[j], s_jk, s_jk, s_jj[k];
        const DualFaultVertices v = dual_fault_vertices(s_ff, p.sigma_rad);
        // A combination the test cannot see: any node it moves is unbounded.
        for (Eigen::Index c = 0; c < v.unseen.cols(); ++c) ob.rows.push_back(combined(ob.rows[j], ob.rows[k], v.unseen.col(c)));
        for (Eigen::Index c = 0; c < 2; ++c) {
          const double fj = v.vertices(0, c), fk = v.vertices(1, c);
          if (fj == 0.0 && fk == 0.0) continue;
          ob.vertices.push_back({static_cast<int>(j), static_cast<int>(k), fj, fk});
          ob.vertex_bound = std::max(ob.vertex_bound, std::abs(fj) + std::abs(fk));
        }
      }
    if (!ob.rows.empty()) observations.push_back(std::move(ob));
  }
  // The nodes in column order, so a group's unit vectors start the forward solve late.
  std::vector<int> free_nodes;
  for (std::size_t i = 0; i < p.nodes.size(); ++i)
    if (l.node_col[i] >= 0) free_nodes.push_back(static_cast<int>(i));
  std::sort(free_nodes.begin(), free_nodes.end(), [&](int a, int b) { return l.node_col[a] < l.node_col[b]; });
  // Groups of nodes small enough that their inverse columns stay in cache while every measurement
  // reads them. The solve is ours, not Eigen's one right-hand side at a time: with the right-hand
  // sides of a group side by side (row-major), each entry of L updates a contiguous row of them.
  constexpr Eigen::Index kGroup = 16;
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 2 * kGroup, Eigen::RowMajor>;
  const SparseMatrix& factor = ldlt.matrixL().nestedExpression();  // no permutation: the natural order
  const VectorXd& d = ldlt.vectorD();
  const std::size_t groups = (free_nodes.size() + kGroup - 1) / kGroup;
  auto group_work = [&](std::size_t g) {
    const std::size_t first = g * kGroup;
    const auto count = static_cast<Eigen::Index>(std::min<std::size_t>(kGroup, free_nodes.size() - first));
    Rows x = Rows::Zero(l.cols, 2 * kGroup);  // (JᵀJ)⁻¹ at the group's columns: row c, node b's x and y
    int start = l.cols;
    for (Eigen::Index b = 0; b < count; ++b) {
      const int c = l.node_col[free_nodes[first + static_cast<std::size_t>(b)]];
      x(c, 2 * b) = 1.0;
      x(c + 1, 2 * b + 1) = 1.0;
      start = std::min(start, c);
    }
    for (int j = start; j < l.cols; ++j)  // L y = e (unit lower)
      for (SparseMatrix::InnerIterator it(factor, j); it; ++it)
        if (it.row() > j) x.row(it.row()) -= it.value() * x.row(j);
    for (int j = 0; j < l.cols; ++j) x.row(j) /= d(j);
    for (int j = l.cols - 1; j >= 0; --j)  // Lᵀ x = D⁻¹ y
      for (SparseMatrix::InnerIterator it(factor, j); it; ++it)
        if (it.row() > j) x.row(j) -= it.value() * x.row(it.row());
    using Moves = Eigen::Array<double, 1, 2 * kGroup>;  // per node of the group, its x and y move
    std::vector<Moves> moves;
    Eigen::Array<double, 1, kGroup> worst_sq = Eigen::Array<double, 1, kGroup>::Zero();
    Eigen::Array<double, 1, kGroup> h_sq, largest_sq;
    for (const Observation& ob : observations) {
      moves.resize(ob.rows.size());
      largest_sq.setZero();
      for (std::size_t k = 0; k < ob.rows.size(); ++k) {
        const Row& r = ob.rows[k];
        Moves& m = moves[k];
        m.setZero();
        for (const auto& [c, v] : r.entries) m += v * x.row(c).array();
        for (Eigen::Index b = 0; b < kGroup; ++b) h_sq(b) = m(2 * b) * m(2 * b) + m(2 * b + 1) * m(2 * b + 1);
        if (k < ob.measured) largest_sq = largest_sq.max(h_sq);
        if (std::isfinite(r.scale_sq)) worst_sq = worst_sq.max(h_sq * r.scale_sq);
        else worst_sq = (h_sq * sigma_sq > negligible_sq).select(inf, worst_sq);
      }
      if (ob.vertices.empty()) continue;
      for (Eigen::Index b = 0; b < count; ++b) {
        // Most observations are too far from the node for any vertex to matter.
        if (ob.vertex_bound * ob.vertex_bound * largest_sq(b) <= worst_sq(b)) continue;
        for (const Vertex& v : ob.vertices) {
          const Moves& uj = moves[static_cast<std::size_t>(v.j)];
          const Moves& uk = moves[static_cast<std::size_t>(v.k)];
          const double ex = v.fj * uj(2 * b) + v.fk * uk(2 * b), ey = v.fj * uj(2 * b + 1) + v.fk * uk(2 * b + 1);
          worst_sq(b) = std::max(worst_sq(b), ex * ex + ey * ey);
        }
      }
    }
    for (Eigen::Index b = 0; b < count; ++b) out[free_nodes[first + static_cast<std::size_t>(b)]].max_slope_m = std::sqrt(worst_sq(b));
  };
  const std::size_t threads = std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), groups / 4);
  if (threads <= 1) {
    for (std::size_t g = 0; g < groups; ++g) group_work(g);
  } else {
    std::atomic<std::size_t> next{0};
    auto drain = [&] {
      for (std::size_t g = next++; g < groups; g = next++) group_work(g);
    };
    std::vector<std::thread> helpers;
    for (std::size_t t = 1; t < threads; ++t) helpers.emplace_back(drain);
    drain();
    for (auto& t : helpers) t.join();
  }
  return out;
}

Result<NetworkSolution> network_crlb(const NetworkProblem& p) {
  if (auto e = check(p)) return *e;
  const Layout l = layout(p, true);
  const State s = start_state(p);
  Normal normal;
  accumulate(p, l, s, normal, /*with_rhs=*/false);
  NetworkSolution out;
  out.nodes = s.nodes;
  out.measurements = normal.measurements;
  out.parameters = l.cols;
  out.converged = true;
  covariances(p, l, assemble(normal, l.cols), out);
  return out;
}

}  // namespace swarm::positioning
