#include "swarm/control/estimator.hpp"

#include "swarm/control/adjustment.hpp"
#include "swarm/positioning/chi_square.hpp"
#include "swarm/positioning/geometry.hpp"
#include "swarm/positioning/network.hpp"
#include "swarm/positioning/parity.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <tuple>

namespace swarm::control {
namespace {

using positioning::Vec2;

constexpr double kDefaultSigmaRad = 1.7453292519943295e-3;  // 0.1°, weights when noise-free
// A residual beyond the gate is a gross error, not noise. The gate grows with the window so that a
// good measurement is taken out in about one solve in a hundred whatever the swarm's size: |z| > g
// has probability below √(2/π)·e^(−g²/2)/g, so g = √(2 ln(N/0.01)) for N measurements (4.3σ at
// 100, 5.4σ at 18 000, never below 4σ), while multipath of degrees (tens of σ) is caught.
constexpr double kFalseGatePerSolve = 0.01;
constexpr std::size_t kMaxGatedPerRound = 32;

bool is_known(const positioning::SourceRef& ref) { return std::holds_alternative<positioning::EmitterId>(ref); }

bool anonymous(const ReceiverMeasurement& m) {
  return std::any_of(m.angles.begin(), m.angles.end(), [](const auto& a) { return !is_known(a.a) || !is_known(a.b); }) ||
         std::any_of(m.bearings.begin(), m.bearings.end(), [](const auto& b) { return !is_known(b.emitter); });
}

// The part of a measurement the joint solve can use: entries between known emitters.
ReceiverMeasurement known_only(const ReceiverMeasurement& m) {
  ReceiverMeasurement k;
  k.receiver = m.receiver;
  for (const auto& a : m.angles)
    if (is_known(a.a) && is_known(a.b)) k.angles.push_back(a);
  for (const auto& b : m.bearings)
    if (is_known(b.emitter)) k.bearings.push_back(b);
  return k;
}

// Renames the anonymous sources `resolved` maps to emitter numbers.
ReceiverMeasurement rename(const ReceiverMeasurement& m, const std::map<std::string, int>& resolved) {
  if (resolved.empty()) return m;
  auto fix = [&](positioning::SourceRef& ref) {
    if (const auto* name = std::get_if<std::string>(&ref))
      if (const auto it = resolved.find(*name); it != resolved.end()) ref = it->second;
  };
  ReceiverMeasurement r = m;
  for (auto& a : r.angles) {
    fix(a.a);
    fix(a.b);
  }
  for (auto& b : r.bearings) fix(b.emitter);
  return r;
}

// Anonymous signals that every located receiver attributes to the same drone, and that no other
// signal is attributed to.
std::map<std::string, int> resolve_signals(const std::map<int, DroneFix>& fixes) {
  std::map<std::string, std::set<int>> votes;
  for (const auto& [id, f] : fixes)
    for (const auto& [signal, emitter] : f.assignment) votes[signal].insert(emitter);
  std::map<std::string, int> resolved;
  std::map<int, int> claimed;
  for (const auto& [signal, ids] : votes)
    if (ids.size() == 1) {
      resolved[signal] = *ids.begin();
      ++claimed[*ids.begin()];
    }
  std::erase_if(resolved, [&](const auto& kv) { return claimed[kv.second] > 1; });
  return resolved;
}

}  // namespace

std::variant<DroneFix, std::string> SwarmEstimator::locate_one(const ReceiverMeasurement& m, const std::vector<positioning::Emitter>& emitters,
                                                               const SwarmBelief& beliefs,
                                                               const std::vector<positioning::Emitter>& candidates) const {
  const auto b = beliefs.find(m.receiver);
  if (b == beliefs.end()) return std::string("unknown_emitter");
  positioning::LocateRequest r;
  r.emitters = emitters;
  r.angles = m.angles;
  r.bearings = m.bearings;
  r.sigma_rad = sigma_rad_;
  r.prior = positioning::Prior{b->second.position, plausible_radius(formation_, b->second)};
  if (anonymous(m)) r.candidates = candidates;
  auto fix = positioning::locate(r);
  if (!fix) return std::string(positioning::to_string(fix.error().code));
  DroneFix f;
  f.estimate = make_estimate(m.receiver, fix->position, fix->covariance);
  f.method = fix->method;
  f.heading_rad = fix->heading_rad;
  f.residual_rad = fix->residual_rad;
  f.assignment = fix->assignment;
  return f;
}

double plausible_radius(const Formation& formation, const DroneBelief& b) {
  return std::max(0.4 * formation.spacing_m(), 4.0 * std::sqrt(b.covariance.trace()));
}

SwarmEstimator::SwarmEstimator(Formation formation, const AdjustmentConfig& config)
    : formation_(std::move(formation)),
      model_(config.model),
      sigma_rad_(config.sigma_rad > 0 ? config.sigma_rad : kDefaultSigmaRad),
      tolerance_m_(config.tolerance_m),
      cooperative_(config.estimation == Estimation::cooperative),
      // With drift the positions of past rounds are not the ones now minus the odometry: each round
      // goes to the history (where the drift is added) as soon as it is solved, a filter.
      window_rounds_(config.drift_m > 0 ? 1 : std::max(1, config.window_rounds)),
      keep_history_(config.keep_history),
      drift_m_(config.drift_m),
      integrity_(config.integrity),
      noise_free_(!(config.sigma_rad > 0)) {}

DroneEstimate SwarmEstimator::make_estimate(int drone, const Vec2& position, const Eigen::Matrix2d& covariance) const {
  const auto slot = formation_.slot(drone);
  return {drone, position, covariance, slot ? (*slot - position).norm() : 0.0};
}

void SwarmEstimator::protect(DroneEstimate& e, const positioning::FaultSensitivity& s) const {
  e.protection_level_m = positioning::protection_level(s, integrity_);
  // A noise-free sensor (σ = 0) has no noise or fault model for the level to bound: it is reported
  // (at the default weights' σ) but no estimate is held back on it.
  e.integrity = noise_free_ ? positioning::IntegrityState::ok : positioning::state_for(e.protection_level_m, integrity_);
}

ReceiverMeasurement SwarmEstimator::screened(const ReceiverMeasurement& m, const SwarmBelief& beliefs, RoundEstimates& out) const {
  if (model_ != positioning::MeasurementModel::pair_angles || m.angles.size() < 3) return m;
  const auto receiver = beliefs.find(m.receiver);
  if (receiver == beliefs.end()) return m;
  // The known emitters' angles, by index; the directions guessed from the beliefs (the parity test
  // itself does not depend on them, only where its fit starts).
  std::vector<int> ids;
  std::vector<positioning::IndexedAngle> indexed;
  std::vector<std::size_t> entry;  // indexed angle → its place in m.angles
  auto index_of = [&](int id) {
    const auto it = std::find(ids.begin(), ids.end(), id);
    if (it != ids.end()) return static_cast<int>(it - ids.begin());
    ids.push_back(id);
    return static_cast<int>(ids.size()) - 1;
  };
  for (std::size_t k = 0; k < m.angles.size(); ++k) {
    const auto& a = m.angles[k];
    if (!is_known(a.a) || !is_known(a.b)) continue;
    const int ia = std::get<positioning::EmitterId>(a.a), ib = std::get<positioning::EmitterId>(a.b);
    if (!beliefs.count(ia) || !beliefs.count(ib) || ia == ib || !std::isfinite(a.rad)) continue;
    indexed.push_back({index_of(ia), index_of(ib), a.rad});
    entry.push_back(k);
  }
  if (indexed.size() < 3) return m;
  std::vector<double> directions;
  for (int id : ids) directions.push_back(positioning::bearing_to(receiver->second.position, beliefs.at(id).position));
  const positioning::ParityScreen screen = positioning::screen_pair_angles(indexed, directions, sigma_rad_, integrity_.false_alarm);
  if (screen.consistent && screen.excluded.empty()) return m;
  std::vector<std::size_t> drop;
  if (screen.consistent) {
    for (int i : screen.excluded) drop.push_back(entry[static_cast<std::size_t>(i)]);
  } else {
    drop = entry;  // a fault detected and not excluded: none of these angles can be trusted
    out.alerts.insert(m.receiver);
  }
  out.outliers[m.receiver] += static_cast<int>(drop.size());
  std::sort(drop.rbegin(), drop.rend());
  ReceiverMeasurement r = m;
  for (std::size_t k : drop) r.angles.erase(r.angles.begin() + static_cast<long>(k));
  return r;
}

void SwarmEstimator::protect_own(DroneFix& fix, const ReceiverMeasurement& m, const SwarmBelief& beliefs) const {
  const bool bearings = model_ == positioning::MeasurementModel::bearings;
  const Vec2 x = fix.estimate.position;
  // Unknowns: the receiver (x, y), its heading (bearings), then every emitter believed with an
  // uncertainty (trusted ones are exact).
  std::map<int, int> column;
  const int own = bearings ? 3 : 2;
  int cols = own;
  auto emitter_id = [&](const positioning::SourceRef& ref) -> std::optional<int> {
    if (const auto* id = std::get_if<positioning::EmitterId>(&ref)) return *id;
    if (const auto it = fix.assignment.find(std::get<std::string>(ref)); it != fix.assignment.end()) return it->second;
    return std::nullopt;
  };
  auto believed = [&](int id) -> const DroneBelief* {
    const auto it = beliefs.find(id);
    return it == beliefs.end() ? nullptr : &it->second;
  };
  auto col_of = [&](int id) {
    const DroneBelief* b = believed(id);
    if (!b || b->trusted || !(b->covariance.trace() > 0.0)) return -1;
    const auto [it, fresh] = column.try_emplace(id, cols);
    if (fresh) cols += 2;
    return it->second;
  };
  struct Row {
    Eigen::Vector3d own = Eigen::Vector3d::Zero();
    double residual = 0.0;  // measured − predicted at the fix, emitters at their beliefs (rad)
    std::vector<std::pair<int, Vec2>> emitters;
  };
  std::vector<Row> rows;
  if (bearings) {
    for (const auto& b : m.bearings) {
      const auto id = emitter_id(b.emitter);
      const DroneBelief* e = id ? believed(*id) : nullptr;
      if (!e) continue;
      const Vec2 g = positioning::bearing_gradient(x, e->position);
      Row r;
      r.own << g.x(), g.y(), -1.0;
      r.residual = positioning::wrap_angle(b.rad - (positioning::bearing_to(x, e->position) - fix.heading_rad.value_or(0.0)));
      if (const int c = col_of(*id); c >= 0) r.emitters.emplace_back(c, -g);
      rows.push_back(std::move(r));
    }
  } else {
    for (const auto& a : m.angles) {
      const auto ia = emitter_id(a.a), ib = emitter_id(a.b);
      const DroneBelief* ea = ia ? believed(*ia) : nullptr;
      const DroneBelief* eb = ib ? believed(*ib) : nullptr;
      if (!ea || !eb) continue;
      const double d = positioning::wrap_angle(positioning::bearing_to(x, eb->position) - positioning::bearing_to(x, ea->position));
      const double sign = d < 0 ? -1.0 : 1.0;
      const Vec2 ga = positioning::bearing_gradient(x, ea->position), gb = positioning::bearing_gradient(x, eb->position);
      Row r;
      r.own.head<2>() = sign * (gb - ga);
      r.residual = a.rad - std::abs(d);
      if (const int c = col_of(*ib); c >= 0) r.emitters.emplace_back(c, -sign * gb);
      if (const int c = col_of(*ia); c >= 0) r.emitters.emplace_back(c, sign * ga);
      rows.push_back(std::move(r));
    }
  }
  const auto n = static_cast<Eigen::Index>(rows.size() + 2 * column.size());
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(n, cols);
  Eigen::Index k = 0;
  for (const Row& r : rows) {
    jac.row(k).head(own) = r.own.head(own).transpose();
    for (const auto& [c, v] : r.emitters) jac.block<1, 2>(k, c) += v.transpose();
    ++k;
  }
  // An emitter's belief as two prior rows, whitened to the angle noise: σ·L⁻¹ with LLᵀ its covariance.
  for (const auto& [id, c] : column) {
    const Eigen::LLT<Eigen::Matrix2d> llt(beliefs.at(id).covariance + 1e-12 * Eigen::Matrix2d::Identity());
    const Eigen::Matrix2d whiten = sigma_rad_ * Eigen::Matrix2d(llt.matrixL()).inverse();
    jac.block<2, 2>(k, c) = whiten;
    k += 2;
  }
  const auto measured = static_cast<Eigen::Index>(rows.size());
  positioning::FaultSensitivity s = positioning::dense_sensitivity(jac, sigma_rad_, measured);
  // Both tests below are run: χ² ≤ T² bounds every |wⱼ| by T as well (Cauchy-Schwarz), so the level
  // is that of the tighter one (T for a few measurements: 3.3σ with one redundant).
  s.detection_sigmas = std::min(positioning::detection_sigmas(static_cast<int>(measured), kFalseGatePerSolve),
                                std::sqrt(positioning::test_threshold(s.dof, integrity_.false_alarm)));
  // The fix's own covariance already has the emitters' uncertainty left out; the model's includes it.
  protect(fix.estimate, s);
  // The level's tests on the same model: the measurements' residuals at the fix (the prior rows' are
  // zero there), what the model cannot absorb of them, against χ²(n − p) and each normalised (data
  // snooping, as the window's). With uncertain emitters, an emitter's believed error is not mistaken
  // for a fault.
  if (noise_free_ || s.dof < 1) return;
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
  for (std::size_t j = 0; j < rows.size(); ++j) r(static_cast<Eigen::Index>(j)) = rows[j].residual;
  const Eigen::MatrixXd normal = jac.transpose() * jac;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success) return;
  const Eigen::VectorXd unexplained = (r - jac * ldlt.solve(jac.transpose() * r)) / sigma_rad_;
  const Eigen::VectorXd w = positioning::dense_normalized_residuals(jac, r, sigma_rad_, measured);
  if (unexplained.squaredNorm() > positioning::test_threshold(s.dof, integrity_.false_alarm) ||
      (w.size() > 0 && w.cwiseAbs().maxCoeff() > s.detection_sigmas))
    fix.estimate.integrity = positioning::IntegrityState::alert;
}

bool SwarmEstimator::solve_window(const SwarmBelief& beliefs, const std::map<int, DroneFix>& fixes, const std::vector<ReceiverMeasurement>& receivers,
                                  RoundEstimates& out, std::size_t max_gated, std::string& failure) {
  auto own_measurement = [&](int id) {
    return &*std::find_if(receivers.begin(), receivers.end(), [&](const ReceiverMeasurement& m) { return m.receiver == id; });
  };
  // Nodes: every drone believed in, in id order.
  std::vector<int> ids;
  std::map<int, int> node;
  positioning::NetworkProblem net;
  net.model = model_;
  net.sigma_rad = sigma_rad_;
  for (const auto& [id, b] : beliefs) {
    node[id] = static_cast<int>(ids.size());
    ids.push_back(id);
    net.nodes.push_back(b.position);
    net.anchored.push_back(b.trusted);
  }
  // A past round's position of a drone is its position now minus what it flew since (odometry). A
  // past observation involving a drone without odometry then or now (an anonymous emitter) is left out.
  const WindowRound& current = window_.back();
  const std::map<int, Vec2>& now = current.odometry;
  auto knows = [&](const WindowRound& w, int id) { return &w == &current || (now.count(id) && w.odometry.count(id)); };
  auto moved = [&](const WindowRound& w, int id) -> Vec2 {
    if (&w == &current) return Vec2::Zero();
    return now.at(id) - w.odometry.at(id);
  };
  std::vector<bool> observed(ids.size(), false);
  // Per observation of `net`: its round, receiver entry, and each measurement's entry there.
  struct Source {
    WindowRound* round;
    std::size_t receiver;
    std::vector<std::size_t> entries;
  };
  std::vector<Source> sources;
  for (WindowRound& w : window_) {
    if (std::any_of(w.emitters.begin(), w.emitters.end(), [&](int id) { return !node.count(id) || !knows(w, id); })) continue;
    for (std::size_t r = 0; r < w.receivers.size(); ++r) {
      const ReceiverMeasurement& m = w.receivers[r];
      if (!node.count(m.receiver) || !knows(w, m.receiver)) continue;
      Source source{&w, r, {}};
      observed[node.at(m.receiver)] = true;
      for (int id : w.emitters) observed[node.at(id)] = true;
      positioning::NetworkObservation ob;
      ob.receiver = node.at(m.receiver);
      ob.receiver_offset = -moved(w, m.receiver);
      for (int id : w.emitters) {
        ob.emitters.push_back(node.at(id));
        ob.emitter_offsets.push_back(-moved(w, id));
      }
      auto index_of = [&](const positioning::SourceRef& ref) {
        const int id = std::get<positioning::EmitterId>(ref);
        return static_cast<int>(std::find(w.emitters.begin(), w.emitters.end(), id) - w.emitters.begin());
      };
      // Only entries between this round's emitters: a signal announced by a drone outside the
      // round's plan is known by number but is no emitter of the window (its index is past them).
      const int k = static_cast<int>(w.emitters.size());
      for (std::size_t e = 0; e < m.angles.size(); ++e) {
        const int i = index_of(m.angles[e].a), j = index_of(m.angles[e].b);
        if (i < k && j < k) {
          ob.angles.push_back({i, j, m.angles[e].rad});
          source.entries.push_back(e);
        }
      }
      for (std::size_t e = 0; e < m.bearings.size(); ++e)
        if (const int i = index_of(m.bearings[e].emitter); i < k) {
          ob.bearings.push_back({i, m.bearings[e].rad});
          source.entries.push_back(e);
        }
      net.observations.push_back(std::move(ob));
      sources.push_back(std::move(source));
    }
  }
  // The rounds that left the window, as their information (carried to this round's odometry by estimate()).
  if (!history_.empty()) net.information = history_.to_prior(node, ids.size());
  // Three starts, first success wins: the beliefs (after a joint fix they lie on the set of positions
  // the earlier rounds allow), this round's one-receiver fixes, and the slots. The window's cost is
  // not convex; near the concyclic degeneracy one start can fall into a local minimum another avoids.
  std::vector<std::vector<Vec2>> starts(3, net.nodes);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (beliefs.at(ids[i]).trusted) continue;
    if (const auto it = fixes.find(ids[i]); it != fixes.end()) starts[1][i] = it->second.estimate.position;
    if (const auto slot = formation_.slot(ids[i])) starts[2][i] = *slot;
  }
  // Per start: solve, then take out the worst measurement while one lies beyond the gate (a gross
  // error: multipath, a wrong lock) and solve again. Then the window must fit within noise, or the
  // start fell into a local minimum (or a drone did not fly what its odometry says).
  std::optional<positioning::NetworkSolution> solution;
  std::vector<std::pair<std::size_t, std::size_t>> gated;  // (observation, measurement) taken out, in `net`'s indices
  failure = "network_inconsistent";
  std::vector<std::vector<std::size_t>> all(net.observations.size());  // measurement → index in net
  std::size_t measured = 0;
  for (std::size_t o = 0; o < all.size(); ++o) {
    for (std::size_t k = 0; k < sources[o].entries.size(); ++k) all[o].push_back(k);
    measured += sources[o].entries.size();
  }
  const double gate = positioning::detection_sigmas(static_cast<int>(measured), kFalseGatePerSolve);  // on normalised residuals
  for (const auto& start : starts) {
    // The start is all that differs between attempts: the window is solved in place, and copied
    // only once a gross error must leave it (a copy per attempt would copy the history with it).
    net.nodes = start;
    std::optional<positioning::NetworkProblem> pruned;
    std::vector<std::pair<std::size_t, std::size_t>> removed;
    std::vector<std::vector<std::size_t>> alive;  // per observation, what is left of `all` (once pruned)
    auto attempt = positioning::solve_network(net);
    bool capped = false;
    while (attempt) {
      const auto residuals = positioning::network_normalized_residuals(pruned ? *pruned : net, *attempt);
      std::size_t worst_o = 0, worst_k = 0;
      double worst = 0;
      for (std::size_t o = 0; o < residuals.size(); ++o)
        for (std::size_t k = 0; k < residuals[o].size(); ++k)
          if (std::abs(residuals[o][k]) > worst) {
            worst = std::abs(residuals[o][k]);
            worst_o = o;
            worst_k = k;
          }
      if (worst <= gate) break;
      if (removed.size() >= max_gated) {
        capped = true;
        break;
      }
      if (!pruned) {
        pruned = net;
        alive = all;
      }
      removed.emplace_back(worst_o, alive[worst_o][worst_k]);
      positioning::NetworkProblem& trial = *pruned;
      auto& ob = trial.observations[worst_o];
      if (!ob.angles.empty()) ob.angles.erase(ob.angles.begin() + static_cast<long>(worst_k));
      else ob.bearings.erase(ob.bearings.begin() + static_cast<long>(worst_k));
      alive[worst_o].erase(alive[worst_o].begin() + static_cast<long>(worst_k));
      // Warm: one measurement among many moved the fix by little (a start that fell into a wrong
      // minimum fails the χ² test below and the next start is tried).
      trial.nodes = attempt->nodes;
      attempt = positioning::solve_network(trial);
    }
    if (!attempt) {
      failure = "network_" + std::string(positioning::to_string(attempt.error().code));
      continue;
    }
    if (capped) continue;  // more gross errors than this attempt may exclude
    const int dof = attempt->measurements - attempt->parameters;
    const double cost = attempt->sum_squared / (net.sigma_rad * net.sigma_rad);
    if (dof > 0 && cost > positioning::chi_square_quantile(0.999, dof)) continue;
    solution = std::move(attempt).value();
    if (pruned) net = std::move(*pruned);
    gated = std::move(removed);
    break;
  }
  if (!solution) return false;
  // Gross errors leave the window for good, counted against the receiver that measured them.
  {
    std::map<std::pair<WindowRound*, std::size_t>, std::vector<std::size_t>> drop;  // (round, receiver) → entries
    for (const auto& [o, k] : gated) {
      drop[{sources[o].round, sources[o].receiver}].push_back(sources[o].entries[k]);
      ++out.outliers[sources[o].round->receivers[sources[o].receiver].receiver];
    }
    for (auto& [where, entries] : drop) {
      ReceiverMeasurement& m = where.first->receivers[where.second];
      std::sort(entries.rbegin(), entries.rend());
      for (std::size_t e : entries) {
        if (!m.angles.empty()) m.angles.erase(m.angles.begin() + static_cast<long>(e));
        else m.bearings.erase(m.bearings.begin() + static_cast<long>(e));
      }
    }
  }
  out.cooperative = true;
  // A full window hands its oldest round to the history, linearised at this solution: the best
  // estimate that round will ever be solved at again.
  if (keep_history_ && static_cast<int>(window_.size()) >= window_rounds_) {
    // The window's nodes at this solution and the oldest round's observations alone (every field of
    // positioning::NetworkProblem but the observations and the information prior).
    positioning::NetworkProblem oldest;
    oldest.model = net.model;
    oldest.nodes = solution->nodes;
    oldest.anchored = net.anchored;
    oldest.prior_covariance = net.prior_covariance;
    oldest.sigma_rad = net.sigma_rad;
    for (std::size_t o = 0; o < net.observations.size(); ++o)
      if (sources[o].round == &window_.front()) oldest.observations.push_back(net.observations[o]);
    if (auto lin = positioning::linearize_network(oldest)) {
      history_.add(*lin, ids, now);
      window_.pop_front();
    }
  }
  // Every estimate's protection level from the window it was solved in.
  std::vector<positioning::FaultSensitivity> sensitivity(ids.size());
  if (auto s = positioning::network_sensitivities(net, *solution)) sensitivity = std::move(s).value();
  else
    for (auto& x : sensitivity) x.covariance = Eigen::Matrix2d::Constant(std::numeric_limits<double>::infinity());
  // Every normalised residual of the window passed the gate, and the window χ² at 0.999 (which bounds
  // each by its own threshold too).
  const double window_test = std::sqrt(positioning::chi_square_quantile(0.999, std::max(1, solution->measurements - solution->parameters)));
  for (auto& x : sensitivity) x.detection_sigmas = std::min(gate, window_test);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (beliefs.at(ids[i]).trusted || !observed[i]) continue;
    DroneFix f;
    const auto own = fixes.find(ids[i]);
    if (own != fixes.end()) f = own->second;
    DroneEstimate joint = make_estimate(ids[i], solution->nodes[i], solution->covariance[i]);
    protect(joint, sensitivity[i]);
    f.cooperative = true;
    if (solution->determined[i]) {
      f.estimate = joint;
      f.confirmed = true;
    } else {
      // The window leaves this drone free (too few receivers, or everyone concyclic and nobody
      // moving). Its joint estimate still fits every measurement, so it is the start the next window
      // needs; it counts as confirmed only where the drone's own fix from the emitters' beliefs agrees.
      const bool agrees = own != fixes.end() && (own->second.estimate.position - joint.position).norm() < tolerance_m_;
      if (agrees) protect_own(f, *own_measurement(ids[i]), beliefs);
      f.estimate = agrees ? f.estimate : joint;
      f.confirmed = agrees;
    }
    // A receiver whose own angles failed their parity test with nothing to exclude: not acted on.
    if (out.alerts.count(ids[i])) f.estimate.integrity = positioning::IntegrityState::alert;
    out.fixes.push_back(std::move(f));
  }
  return true;
}

void SwarmEstimator::fuse_with_beliefs(RoundEstimates& out, const SwarmBelief& beliefs) const {
  const double gate = positioning::chi_square_quantile(0.999, 2);
  for (DroneFix& f : out.fixes) {
    const auto it = beliefs.find(f.estimate.drone);
    if (it == beliefs.end() || it->second.trusted) continue;
    const DroneBelief& b = it->second;
    const Eigen::Matrix2d& pe = f.estimate.covariance;
    if (!b.covariance.allFinite() || !(b.covariance.determinant() > 0.0) || !pe.allFinite() || !(pe.determinant() > 0.0)) continue;
    const Vec2 d = f.estimate.position - b.position;
    // A belief the estimate contradicts is left to the controller's re-acquisition, not fused.
    if (d.dot((pe + b.covariance).ldlt().solve(d)) > gate) continue;
    const Eigen::Matrix2d ib = b.covariance.inverse(), ie = pe.inverse();
    const Eigen::Matrix2d fused = (ib + ie).inverse();
    const DroneEstimate e = make_estimate(f.estimate.drone, fused * (ib * b.position + ie * f.estimate.position), fused);
    // The level stays the estimate's: the fused error is a weighted mean of the estimate's (within
    // its level) and the belief's (a fraction of it), so within the larger of the two.
    f.estimate.position = e.position;
    f.estimate.covariance = e.covariance;
    f.estimate.slot_error_m = e.slot_error_m;
  }
}

RoundEstimates SwarmEstimator::estimate(const RoundMeasurements& round, const SwarmBelief& beliefs) {
  RoundEstimates out;
  out.round = round.round;

  // Emitters at their believed positions, in round order.
  std::vector<positioning::Emitter> emitters;
  std::set<int> emitting;
  for (int id : round.emitters) {
    if (const auto it = beliefs.find(id); it != beliefs.end()) {
      emitters.push_back({id, it->second.position});
      emitting.insert(id);
    }
  }

  // 1. Every receiver alone. An anonymous signal may come from any drone but the named emitters and
  //    the drones that listened this round (a listener is silent).
  std::vector<positioning::Emitter> candidates;
  {
    std::set<int> listening;
    for (const ReceiverMeasurement& m : round.receivers) listening.insert(m.receiver);
    for (const auto& [id, b] : beliefs)
      if (!emitting.count(id) && !listening.count(id)) candidates.push_back({id, b.position});
  }
  // 0. Each receiver's angles screened for gross errors by their parity.
  std::vector<ReceiverMeasurement> screened_receivers;
  for (const ReceiverMeasurement& m : round.receivers) screened_receivers.push_back(screened(m, beliefs, out));
  std::map<int, DroneFix> fixes;
  for (const ReceiverMeasurement& m : screened_receivers) {
    auto fix = locate_one(m, emitters, beliefs, candidates);
    if (auto* code = std::get_if<std::string>(&fix)) {
      ++out.rejected[*code];
      out.unlocated[m.receiver] = *code;
      continue;
    }
    fixes[m.receiver] = std::get<DroneFix>(std::move(fix));
  }

  // 1b. Anonymous signals every located receiver attributes to the same drone are resolved: the
  //     receivers that could not tell are located again with it known, and the joint solve uses it.
  const std::map<std::string, int> resolved = resolve_signals(fixes);
  std::vector<int> round_emitters;
  for (int id : round.emitters)
    if (emitting.count(id)) round_emitters.push_back(id);
  for (const auto& [signal, id] : resolved) {
    round_emitters.push_back(id);
    emitters.push_back({id, beliefs.at(id).position});
  }
  std::vector<ReceiverMeasurement> receivers;
  for (const ReceiverMeasurement& m : screened_receivers) receivers.push_back(rename(m, resolved));
  if (!resolved.empty())
    for (const ReceiverMeasurement& m : receivers) {
      if (fixes.count(m.receiver) || !beliefs.count(m.receiver) || anonymous(m)) continue;
      if (std::find(round_emitters.begin(), round_emitters.end(), m.receiver) != round_emitters.end()) continue;
      auto fix = locate_one(m, emitters, beliefs, {});
      if (!std::holds_alternative<DroneFix>(fix)) continue;
      const std::string before = out.unlocated.at(m.receiver);
      if (--out.rejected[before] == 0) out.rejected.erase(before);
      out.unlocated.erase(m.receiver);
      fixes[m.receiver] = std::get<DroneFix>(std::move(fix));
    }

  // 2. Jointly over the window of recent rounds, anchored on the trusted drones. No priors from the
  //    beliefs: they came from these same measurements, which they would count twice.
  if (cooperative_) {
    WindowRound w{round.round, round_emitters, {}, round.odometry};
    for (const ReceiverMeasurement& m : receivers)
      if (std::find(round_emitters.begin(), round_emitters.end(), m.receiver) == round_emitters.end()) w.receivers.push_back(known_only(m));
    window_.push_back(std::move(w));
    while (static_cast<int>(window_.size()) > window_rounds_) window_.pop_front();
    // The history moves with this round's odometry; a drone no longer planned with (or now a
    // reference) leaves it, its information kept as coupling between the others.
    history_.retain(beliefs);
    history_.carry(round.odometry);
    // Every round period since the last round (more than one after silent ones) let the drones drift.
    if (drift_m_ > 0 && last_round_ > 0 && round.round > last_round_) history_.add_drift(drift_m_ * drift_m_ * (round.round - last_round_), sigma_rad_);
    last_round_ = round.round;
    // A round is solved with what the history and the window say, excluding a few gross errors. When
    // it needs more than a few, the prior is the suspect (an undetected fault folded into the history
    // or the window holds a drone where it is not, and every new measurement of it would be rejected
    // against it: lock-in), so the prior is a fault mode of its own: the round is solved again without
    // the history, then with this round alone, and only if neither is consistent with the prior
    // kept and more exclusions allowed. A drone that did not fly what it reported falls back the same way.
    std::string failure;
    const std::size_t measured = [&] {
      std::size_t n = 0;
      for (const WindowRound& held : window_)
        for (const ReceiverMeasurement& m : held.receivers) n += m.angles.size() + m.bearings.size();
      return n;
    }();
    const std::size_t few = std::max<std::size_t>(2, measured / 50);
    // What each attempt keeps of the prior, and how many exclusions it may make; in order, the first
    // consistent one wins. A failed attempt leaves the window and the history as they were, so they are
    // copied (for the attempts that leave part of them out) only once the first one has failed.
    enum class Keep { all, window, newest };
    const std::array<std::pair<Keep, std::size_t>, 5> attempts{
        {{Keep::all, few}, {Keep::window, few}, {Keep::newest, few}, {Keep::all, kMaxGatedPerRound}, {Keep::newest, kMaxGatedPerRound}}};
    bool solved = solve_window(beliefs, fixes, receivers, out, few, failure);
    if (!solved) {
      const std::deque<WindowRound> window = window_;
      const InformationHistory history = history_;
      std::set<std::tuple<std::size_t, bool, std::size_t>> tried{{window.size(), !history.empty(), few}};
      for (const auto& [keep, max_gated] : attempts) {
        const std::size_t rounds = keep == Keep::newest ? 1 : window.size();
        const bool with_history = keep == Keep::all && !history.empty();
        if (!tried.insert({rounds, with_history, max_gated}).second) continue;  // the same problem again
        window_ = window;
        history_ = history;
        if (!with_history) history_.clear();
        window_.erase(window_.begin(), window_.end() - static_cast<long>(rounds));
        if ((solved = solve_window(beliefs, fixes, receivers, out, max_gated, failure))) {
          // This round alone, every earlier one left out: its estimates are independent of the
          // beliefs, which came from those rounds. Where a drone's estimate agrees with its belief,
          // the two are fused; moving it on this round alone would only add this round's noise.
          if (keep == Keep::newest && (window.size() > 1 || !history.empty())) fuse_with_beliefs(out, beliefs);
          break;
        }
      }
    }
    if (!solved) ++out.rejected[failure];
  }
  if (!out.cooperative)
    for (auto& [id, f] : fixes) {
      // Each fix's protection level and own test, now that its own estimate is what is reported.
      const int drone = id;  // (a structured binding cannot be captured before C++20's clang 16)
      protect_own(f, *std::find_if(receivers.begin(), receivers.end(), [&](const ReceiverMeasurement& m) { return m.receiver == drone; }),
                  beliefs);
      if (out.alerts.count(id)) f.estimate.integrity = positioning::IntegrityState::alert;
      out.fixes.push_back(std::move(f));
    }
  return out;
}

void SwarmEstimator::forget_odometry(int drone) {
  for (WindowRound& w : window_) w.odometry.erase(drone);
  history_.marginalise_out(drone);
}

void SwarmEstimator::remember(const RoundMeasurements& round) {
  if (!cooperative_ || (!window_.empty() && round.round <= window_.back().round)) return;
  WindowRound w{round.round, round.emitters, {}, round.odometry};
  for (const ReceiverMeasurement& m : round.receivers)
    if (std::find(round.emitters.begin(), round.emitters.end(), m.receiver) == round.emitters.end()) w.receivers.push_back(known_only(m));
  window_.push_back(std::move(w));
  while (static_cast<int>(window_.size()) > window_rounds_) window_.pop_front();
}

}  // namespace swarm::control
