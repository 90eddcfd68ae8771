#include "swarm/control/policies/crlb_greedy.hpp"

#include "swarm/control/triangular_inverse.hpp"

#include "swarm/positioning/crlb.hpp"
#include "swarm/positioning/network.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <map>
#include <limits>

namespace swarm::control {

CrlbGreedyPolicy::CrlbGreedyPolicy(const Formation& formation, PolicyConfig config, std::size_t exhaustive_limit)
    : formation_(formation), config_(config), exhaustive_limit_(exhaustive_limit) {}

namespace {

// Every k-th element so that at most `limit` remain, spread over the whole list.
std::vector<int> spread_sample(const std::vector<int>& ids, std::size_t limit) {
  if (ids.size() <= limit || limit == 0) return ids;
  std::vector<int> out;
  for (std::size_t i = 0; i < limit; ++i) out.push_back(ids[i * ids.size() / limit]);
  return out;
}

}  // namespace

double CrlbGreedyPolicy::history_score(const positioning::NetworkProblem& net, const std::map<int, int>& node) const {
  // Σ over the free drones of trace(σ² M⁻¹), M = the history's information (the sample's marginal in
  // large swarms) plus this round's, dense: M is small (2 per drone of the problem) and dense once the
  // history couples everyone, where the sparse factorisation only adds overhead.
  const auto round = positioning::linearize_network(net);
  if (!round) return 1e12;
  std::vector<int> column(net.nodes.size(), -1);
  int n = 0;
  for (std::size_t k = 0; k < net.nodes.size(); ++k)
    if (!net.anchored[k]) {
      column[k] = n;
      n += 2;
    }
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (const auto& b : round->blocks) m.block<2, 2>(column[b.row], column[b.col]) += b.value;
  std::vector<int> renumber(sample_->node.size(), -1);  // sample node → this problem's column
  for (const auto& [id, k] : sample_->node)
    if (const auto it = node.find(id); it != node.end()) renumber[k] = column[it->second];
  for (const auto& b : sample_->prior.blocks)
    if (renumber[b.row] >= 0 && renumber[b.col] >= 0) m.block<2, 2>(renumber[b.row], renumber[b.col]) += b.value;
  if (n == 0) return 0.0;
  const Eigen::VectorXd own = m.diagonal();
  m.diagonal() += 1e-10 * own.cwiseMax(1e-300);
  const Eigen::LLT<Eigen::MatrixXd> llt(m);
  if (llt.info() != Eigen::Success) return 1e12;
  // Only the diagonal of M⁻¹ = L⁻ᵀL⁻¹ is wanted: the squared column norms of L⁻¹ (half of a full inverse).
  Eigen::MatrixXd inverse_l = llt.matrixL();
  invert_lower(inverse_l);
  const Eigen::VectorXd diagonal = inverse_l.colwise().squaredNorm().transpose();
  const double var = config_.sigma_rad * config_.sigma_rad;
  double total = 0.0;
  for (int c = 0; c < n; c += 2) {
    const double trace = diagonal(c) + diagonal(c + 1);
    // Free: a direction the data leave to the regularisation (as network_crlb's `determined`).
    const bool determined = trace < 1e6 / std::max(std::min(own(c), own(c + 1)), 1e-300);
    total += determined ? var * trace : 1e6;
  }
  return total;
}

bool CrlbGreedyPolicy::use_history(const SwarmBelief& belief) const {
  return config_.history && config_.emitters_are_estimated && belief.size() <= config_.history_dense_limit;
}

positioning::NetworkProblem CrlbGreedyPolicy::round_problem(const std::vector<int>& emitters, const std::vector<int>& listeners,
                                                            const SwarmBelief& belief, std::map<int, int>& node) const {
  positioning::NetworkProblem net;
  net.model = config_.model;
  net.sigma_rad = config_.sigma_rad;
  auto add_node = [&](int id) {
    const DroneBelief& b = belief.at(id);
    node[id] = static_cast<int>(net.nodes.size());
    net.nodes.push_back(b.position);
    net.anchored.push_back(b.trusted);
    net.prior_covariance.push_back(Eigen::Matrix2d::Zero());
  };
  for (int id : emitters) add_node(id);
  for (int id : listeners) add_node(id);
  for (int id : listeners) {
    positioning::NetworkObservation ob;
    ob.receiver = node.at(id);
    for (int e : emitters) {
      ob.emitters.push_back(node.at(e));
      ob.emitter_offsets.push_back(Vec2::Zero());
    }
    const int n = static_cast<int>(emitters.size());
    if (config_.model == positioning::MeasurementModel::pair_angles) {
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) ob.angles.push_back({a, b, 0.0});
    } else {
      for (int e = 0; e < n; ++e) ob.bearings.push_back({e, 0.0});
    }
    net.observations.push_back(std::move(ob));
  }
  return net;
}

double CrlbGreedyPolicy::score(const std::vector<int>& emitters, const SwarmBelief& belief, int round) const {
  std::vector<int> listeners;
  for (const auto& [id, b] : belief)
    if (std::find(emitters.begin(), emitters.end(), id) == emitters.end()) listeners.push_back(id);
  listeners = spread_sample(listeners, config_.receiver_sample);
  std::vector<Vec2> positions;
  std::vector<bool> anchored;
  int anchors = 0;
  double duty = 0.0;
  for (int id : emitters) {
    const DroneBelief& b = belief.at(id);
    positions.push_back(b.position);
    anchored.push_back(b.trusted);
    anchors += b.trusted ? 1 : 0;
    duty += 1e-6 * b.emissions;  // rotate the duty between equally good sets
    // A drone not fixed since it last moved should listen: emitting, it may not be confirmed.
    if (!b.trusted && b.moved_since_fix && b.last_fix_round >= 0 && !config_.history) duty += 1e3;
    if (!config_.emitters_are_estimated && b.last_emit_round == round - 1) duty += 1e6;
  }
  const int n = static_cast<int>(positions.size());
  auto measurements = [&](auto& target) {
    if (config_.model == positioning::MeasurementModel::pair_angles) {
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) target.angles.push_back({a, b, 0.0});
    } else {
      for (int e = 0; e < n; ++e) target.bearings.push_back({e, 0.0});
    }
  };

  // Cooperative: the joint bound covers receivers and untrusted emitters alike, and catches sets that
  // are fine one receiver at a time but jointly weak. With history it is the bound given every earlier
  // schedule too; without, the emitters' beliefs are priors (a poorly established emitter costs what
  // it really costs).
  if (config_.emitters_are_estimated && anchors >= 1) {
    // With history, the drones of this round's scoring sample listen (select() prepared it).
    const bool history = sample_.has_value();
    std::vector<int> heard;
    if (history)
      for (const auto& [id, b] : belief)
        if (std::find(emitters.begin(), emitters.end(), id) == emitters.end() && sample_->node.count(id)) heard.push_back(id);
    std::map<int, int> node;
    positioning::NetworkProblem net = round_problem(emitters, history ? heard : listeners, belief, node);
    if (history) return duty + history_score(net, node);
    for (const auto& [id, k] : node) net.prior_covariance[k] = belief.at(id).covariance;
    const auto bound = positioning::network_crlb(net);
    if (!bound) return 1e12 + duty;
    double total = duty;
    for (std::size_t i = 0; i < bound->covariance.size(); ++i) total += bound->determined[i] ? bound->covariance[i].trace() : 1e6;
    return total;
  }

  // One receiver at a time, emitters taken at their beliefs: a poorly established emitter misleads
  // every receiver by about its own error, so its belief uncertainty counts against it.
  positioning::Problem geometry;
  geometry.model = config_.model;
  geometry.emitters = positions;
  measurements(geometry);
  double total = duty;
  for (int id : emitters) total += belief.at(id).covariance.trace();
  for (int id : listeners) {
    const auto bound = positioning::crlb(geometry, belief.at(id).position, config_.sigma_rad);
    // An unobservable receiver is the worst outcome a schedule can have.
    total += bound ? bound->rmse_m * bound->rmse_m : 1e12;
  }
  return total;
}

std::vector<int> CrlbGreedyPolicy::candidates(int round, const SwarmBelief& belief) const {
  std::vector<int> pool, trusted, others;
  for (const auto& [id, b] : belief) {
    if (id == formation_.origin_id()) continue;
    (b.trusted ? trusted : others).push_back(id);
  }
  // Rotated with the round, every drone of a large swarm gets its turn; fixed, the same beacons.
  if (config_.rotate_candidates && others.size() > config_.candidate_limit)
    std::rotate(others.begin(), others.begin() + static_cast<long>((round * 7) % others.size()), others.end());
  pool = trusted;
  for (int id : spread_sample(others, config_.candidate_limit)) pool.push_back(id);
  return pool;
}

std::vector<int> CrlbGreedyPolicy::select(int round, const SwarmBelief& belief) {
  const bool history = use_history(belief);
  if (history) predicted_.retain(belief);
  // The rounds since the last schedule (more than one after silent periods) let every drone drift.
  if (history && last_round_ > 0 && round > last_round_)
    predicted_.add_drift(config_.drift_m * config_.drift_m * (round - last_round_), config_.sigma_rad);
  last_round_ = round;
  sample_.reset();
  if (history && !predicted_.empty() && belief.count(formation_.origin_id())) {
    // The drones a candidate is scored on, with what the history says about them, prepared once a
    // round (not per candidate): every drone of a small swarm; in a large one the origin, the
    // candidates and a spread sample of the others, the rest marginalised out (one dense Schur
    // complement).
    Sample s;
    auto add = [&](int id) { s.node.try_emplace(id, static_cast<int>(s.node.size())); };
    if (belief.size() <= config_.history_limit) {
      for (const auto& [id, b] : belief) add(id);
      s.prior = predicted_.to_prior(s.node, s.node.size());
    } else {
      const std::vector<int> pool = candidates(round, belief);
      std::vector<int> others;
      for (const auto& [id, b] : belief)
        if (id != formation_.origin_id() && std::find(pool.begin(), pool.end(), id) == pool.end()) others.push_back(id);
      add(formation_.origin_id());
      for (int id : pool) add(id);
      for (int id : spread_sample(others, config_.receiver_sample)) add(id);
      s.prior = predicted_.marginal(s.node, s.node.size());
    }
    sample_ = std::move(s);
  }
  std::vector<int> chosen = choose(round, belief);
  sample_.reset();  // this round's: a later score() outside select() must not use it
  if (history && chosen.size() >= 2) {
    // What this round will give the estimator, at today's beliefs: the history the next round is
    // scored against. (Λ only; translations do not change it, so it needs no odometry.)
    std::vector<int> listeners;
    for (const auto& [id, b] : belief)
      if (std::find(chosen.begin(), chosen.end(), id) == chosen.end()) listeners.push_back(id);
    std::map<int, int> node;
    const positioning::NetworkProblem net = round_problem(chosen, listeners, belief, node);
    if (auto lin = positioning::linearize_network(net)) {
      std::vector<int> ids(node.size());
      for (const auto& [id, k] : node) ids[k] = id;
      predicted_.add(*lin, ids);
    }
  }
  return chosen;
}

std::vector<int> CrlbGreedyPolicy::choose(int round, const SwarmBelief& belief) const {
  const int origin = formation_.origin_id();
  // Without the origin there is no frame to score in; without anyone else nothing to choose (k is
  // clamped at 0: the empty pool of a restarted formation that has heard nobody must not fill a mask
  // of -1 entries).
  if (!belief.count(origin)) return {};
  const std::vector<int> pool = candidates(round, belief);
  const int k = std::max(0, std::min<int>(config_.max_emitters, static_cast<int>(pool.size()) - 1));

  // Number of K-subsets, capped to avoid overflow.
  double subsets = 1.0;
  for (int i = 0; i < k; ++i) subsets = subsets * static_cast<double>(pool.size() - i) / (i + 1);

  // The sets of one stage are scored together (in parallel), then compared in the order they were
  // listed: the first of equally good sets wins, as one after the other.
  std::vector<int> best;
  double best_score = std::numeric_limits<double>::infinity();
  auto consider_all = [&](const std::vector<std::vector<int>>& sets) {
    const std::vector<double> scores = score_all(sets, belief, round);
    for (std::size_t i = 0; i < sets.size(); ++i)
      if (scores[i] < best_score) {
        best_score = scores[i];
        best = sets[i];
      }
  };
  auto with_origin = [&](const std::vector<int>& chosen) {
    std::vector<int> set{origin};
    set.insert(set.end(), chosen.begin(), chosen.end());
    return set;
  };
  std::vector<std::vector<int>> sets;
  if (subsets <= static_cast<double>(exhaustive_limit_)) {
    std::vector<bool> mask(pool.size(), false);
    std::fill(mask.begin(), mask.begin() + k, true);
    do {
      std::vector<int> chosen;
      for (std::size_t i = 0; i < pool.size(); ++i)
        if (mask[i]) chosen.push_back(pool[i]);
      sets.push_back(with_origin(chosen));
    } while (std::prev_permutation(mask.begin(), mask.end()));
    consider_all(sets);
    return best;
  }
  // Large swarms: the best pair, then add one emitter at a time while K allows.
  for (std::size_t i = 0; i < pool.size(); ++i)
    for (std::size_t j = i + 1; j < pool.size(); ++j) sets.push_back(with_origin({pool[i], pool[j]}));
  consider_all(sets);
  while (static_cast<int>(best.size()) - 1 < k) {
    const std::vector<int> base = best;
    sets.clear();
    for (int id : pool) {
      if (std::find(base.begin(), base.end(), id) != base.end()) continue;
      std::vector<int> set = base;
      set.push_back(id);
      sets.push_back(std::move(set));
    }
    best_score = std::numeric_limits<double>::infinity();  // the stage's best, even if worse than the pair
    best.clear();
    consider_all(sets);
  }
  return best;
}

std::vector<double> CrlbGreedyPolicy::score_all(const std::vector<std::vector<int>>& sets, const SwarmBelief& belief, int round) const {
  std::vector<double> out(sets.size());
  // Another thread only pays for itself over a few sets (a score takes microseconds to a millisecond).
  constexpr std::size_t kSetsPerThread = 8;
  const unsigned cores = config_.threads > 0 ? config_.threads : std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads = std::clamp<std::size_t>(sets.size() / kSetsPerThread, 1, cores);
  if (threads > 1 && !scoring_threads_) scoring_threads_ = std::make_unique<WorkerPool>(cores - 1);
  std::vector<std::exception_ptr> failed(threads);
  std::atomic<std::size_t> next{0};  // handed out one by one: this VM's two cores differ in speed
  auto work = [&](std::size_t t) {
    try {
      for (std::size_t i = next++; i < sets.size(); i = next++) out[i] = score(sets[i], belief, round);
    } catch (...) {
      failed[t] = std::current_exception();
      next = sets.size();
    }
  };
  if (threads > 1) scoring_threads_->run(threads, work);
  else work(0);
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  return out;
}

}  // namespace swarm::control
