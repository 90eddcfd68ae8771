#include "swarm/control/adjustment.hpp"

#include "swarm/positioning/locate.hpp"
#include "swarm/positioning/chi_square.hpp"
#include "swarm/positioning/network.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace swarm::control {
namespace {

constexpr double kDefaultSigmaRad = 1.7453292519943295e-3;  // 0.1°, weights when noise-free

}  // namespace

AdjustmentController::AdjustmentController(Formation formation, AdjustmentConfig config)
    : formation_(std::move(formation)), config_(std::move(config)) {
  if (config_.trusted.empty()) config_.trusted = {formation_.origin_id(), formation_.axis_id()};
  if (config_.initial_uncertainty_m <= 0.0) config_.initial_uncertainty_m = 0.1 * formation_.spacing_m();
  for (const Slot& s : formation_.slots()) {
    DroneBelief b;
    b.position = s.position;  // a drone believes it sits on its slot until measured
    b.trusted = std::find(config_.trusted.begin(), config_.trusted.end(), s.id) != config_.trusted.end();
    const double u = b.trusted ? 0.0 : config_.initial_uncertainty_m;
    b.covariance = Eigen::Matrix2d::Identity() * u * u;
    b.last_error_m = b.trusted ? 0.0 : 1e300;
    b.moved_since_fix = !b.trusted;
    belief_[s.id] = b;
  }
  PolicyConfig pc;
  pc.max_emitters = config_.max_emitters;
  pc.model = config_.model;
  pc.sigma_rad = effective_sigma();
  pc.emitters_are_estimated = config_.estimation == Estimation::cooperative;
  if (config_.policy == PolicyKind::fixed_schedule) policy_ = std::make_unique<FixedSchedulePolicy>(formation_, config_.max_emitters);
  else policy_ = std::make_unique<CrlbGreedyPolicy>(formation_, pc);
}

DroneEstimate AdjustmentController::estimate(int drone, const Vec2& position, const Eigen::Matrix2d& covariance) const {
  return {drone, position, covariance, (*formation_.slot(drone) - position).norm()};
}

double AdjustmentController::effective_sigma() const { return config_.sigma_rad > 0 ? config_.sigma_rad : kDefaultSigmaRad; }

std::vector<int> AdjustmentController::schedule(int round) {
  std::vector<int> emitters = policy_->select(round, belief_);
  for (int id : emitters) {
    belief_[id].last_emit_round = round;
    ++belief_[id].emissions;
  }
  return emitters;
}

double AdjustmentController::plausible_radius(const DroneBelief& b) const {
  return std::max(0.4 * formation_.spacing_m(), 4.0 * std::sqrt(b.covariance.trace()));
}

void AdjustmentController::command(int round, const DroneEstimate& e, RoundOutcome& out, bool confirmed) {
  DroneBelief& b = belief_[e.drone];
  // A fix far outside what the drone's belief allows is an outlier (a mirror image, a local minimum),
  // not a reason to fly across the formation: reject it and count it.
  if (!b.trusted && (e.position - b.position).norm() > plausible_radius(b)) {
    ++out.rejected["implausible_fix"];
    return;
  }
  if (confirmed) {
    b.last_fix_round = round;
    b.last_error_m = e.slot_error_m;
  }
  out.estimates.push_back(e);
  out.max_estimated_error_m = std::max(out.max_estimated_error_m, e.slot_error_m);
  if (b.trusted) return;  // references define the frame; they stay
  const Vec2 error = *formation_.slot(e.drone) - e.position;
  // Within tolerance: hold. Moving by what is below the tolerance only injects the fix's own error.
  if (error.norm() < config_.tolerance_m) {
    b.position = e.position;
    b.covariance = e.covariance;
    b.moved_since_fix = !confirmed;
    return;
  }
  b.moved_since_fix = true;
  // Well above the noise, move by the commanded fraction of the error. Within noise, average: the
  // n-th fine fix moves by 1/(n+1) of its error, so the slot error shrinks like σ/√n instead of
  // staying at one fix's noise.
  double gain = config_.gain;
  const double noise = config_.sigma_rad > 0 ? std::sqrt(e.covariance.trace()) : 0.0;
  if (error.norm() <= 3.0 * noise) {
    ++b.fine_rounds;
    gain = 1.0 / (b.fine_rounds + 1.0);
  } else {
    b.fine_rounds = 0;
  }
  const Vec2 displacement = gain * error;
  out.commands.push_back({e.drone, displacement});
  // (Eigen vectors are not zeroed by default construction: insert zero explicitly.)
  for (WindowRound& w : window_) w.moved_since.try_emplace(e.drone, Vec2::Zero()).first->second += displacement;
  b.position = e.position + displacement;
  // The belief is as good as the fix, and better for every averaged fine fix.
  b.covariance = e.covariance / (b.fine_rounds + 1.0);
}

bool AdjustmentController::solve_window(const std::map<int, DroneEstimate>& fixes, RoundOutcome& out) {
  // Nodes: every drone of the formation, in belief order.
  std::vector<int> ids;
  std::map<int, int> node;
  positioning::NetworkProblem net;
  net.model = config_.model;
  net.sigma_rad = effective_sigma();
  for (const auto& [id, b] : belief_) {
    node[id] = static_cast<int>(ids.size());
    ids.push_back(id);
    net.nodes.push_back(b.position);
    net.anchored.push_back(b.trusted);
  }
  auto moved = [](const WindowRound& w, int id) {
    const auto it = w.moved_since.find(id);
    return it == w.moved_since.end() ? Vec2(Vec2::Zero()) : Vec2(it->second);
  };
  std::vector<bool> observed(ids.size(), false);
  for (const WindowRound& w : window_) {
    for (const ReceiverMeasurement& m : w.receivers) {
      if (!node.count(m.receiver)) continue;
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
      for (const auto& a : m.angles) ob.angles.push_back({index_of(a.a), index_of(a.b), a.rad});
      for (const auto& b : m.bearings) ob.bearings.push_back({index_of(b.emitter), b.rad});
      net.observations.push_back(std::move(ob));
    }
  }
  // Three starts, first success wins: the beliefs (after a joint fix they lie on the set of positions
  // the earlier rounds allow), this round's one-receiver fixes, and the slots. The window's cost is
  // not convex; near the concyclic degeneracy one start can fall into a local minimum another avoids.
  std::vector<std::vector<Vec2>> starts(3, net.nodes);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (belief_.at(ids[i]).trusted) continue;
    if (const auto it = fixes.find(ids[i]); it != fixes.end()) starts[1][i] = it->second.position;
    starts[2][i] = *formation_.slot(ids[i]);
  }
  std::optional<positioning::NetworkSolution> solution;
  std::string failure = "network_inconsistent";
  for (const auto& start : starts) {
    net.nodes = start;
    auto attempt = positioning::solve_network(net);
    if (!attempt) {
      failure = "network_" + std::string(positioning::to_string(attempt.error().code));
      continue;
    }
    // The window must fit within noise, or the start fell into a local minimum (or a drone did not
    // fly what it was commanded).
    const int dof = attempt->measurements - attempt->parameters;
    const double cost = attempt->sum_squared / (net.sigma_rad * net.sigma_rad);
    if (dof > 0 && cost > positioning::chi_square_quantile(0.999, dof)) continue;
    solution = std::move(attempt).value();
    break;
  }
  if (!solution) {
    ++out.rejected[failure];
    return false;
  }
  out.cooperative = true;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (belief_.at(ids[i]).trusted || !observed[i]) continue;
    const DroneEstimate joint = estimate(ids[i], solution->nodes[i], solution->covariance[i]);
    const auto own = fixes.find(ids[i]);
    if (solution->determined[i]) {
      command(window_.back().round, joint, out);
      continue;
    }
    // The window leaves this drone free (too few receivers, or everyone concyclic and nobody moving).
    // Its joint estimate still fits every measurement, so it is the start the next window needs; it
    // counts as a confirmed fix only where the drone's own fix from the emitters' beliefs agrees.
    const bool agrees = own != fixes.end() && (own->second.position - joint.position).norm() < config_.tolerance_m;
    command(window_.back().round, agrees ? own->second : joint, out, /*confirmed=*/agrees);
  }
  return true;
}

RoundOutcome AdjustmentController::update(const RoundMeasurements& round) {
  RoundOutcome out;
  const double sigma = effective_sigma();

  // Emitters at their believed positions, in round order.
  std::vector<positioning::Emitter> emitters;
  for (int id : round.emitters) emitters.push_back({id, belief_.at(id).position});

  // 1. Every receiver alone.
  std::map<int, DroneEstimate> fixes;
  for (const ReceiverMeasurement& m : round.receivers) {
    if (!belief_.count(m.receiver)) {
      ++out.rejected["unknown_emitter"];
      continue;
    }
    const DroneBelief& b = belief_.at(m.receiver);
    positioning::LocateRequest r;
    r.emitters = emitters;
    r.angles = m.angles;
    r.bearings = m.bearings;
    r.sigma_rad = sigma;
    r.prior = positioning::Prior{b.position, plausible_radius(b)};
    auto fix = positioning::locate(r);
    if (!fix) {
      ++out.rejected[std::string(positioning::to_string(fix.error().code))];
      continue;
    }
    fixes[m.receiver] = estimate(m.receiver, fix->position, fix->covariance);
  }

  // 2. Jointly over the window of recent rounds: receivers and untrusted emitters, anchored on the
  //    trusted drones, each started from its own fix this round (or its belief).
  if (config_.estimation == Estimation::cooperative) {
    window_.push_back({round.round, round.emitters, round.receivers, {}});
    // No priors from the beliefs: they came from these same measurements. (Measured at σ = 0.1° on
    // cumcm-q1-3: beliefs as priors with a one-round window give a mean final error of 0.80 m, the
    // three-round window without them 0.18 m.)
    while (static_cast<int>(window_.size()) > std::max(1, config_.window_rounds)) window_.pop_front();
    // An inconsistent window (a drone did not fly what it was commanded) falls back to this round.
    if (!solve_window(fixes, out) && window_.size() > 1) {
      window_.erase(window_.begin(), window_.end() - 1);
      solve_window(fixes, out);
    }
  }
  if (!out.cooperative)
    for (const auto& [id, fix] : fixes) command(round.round, fix, out);

  // Converged when every untrusted drone's latest fix puts it within tolerance of its slot.
  out.converged = std::all_of(belief_.begin(), belief_.end(), [&](const auto& kv) {
    return kv.second.trusted || kv.second.last_error_m < config_.tolerance_m;
  });
  return out;
}

}  // namespace swarm::control
