#include "swarm/control/adjustment.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::control {
namespace {

constexpr double kDefaultSigmaRad = 1.7453292519943295e-3;  // 0.1°, weights when noise-free

}  // namespace

PolicyConfig policy_config(const AdjustmentConfig& c) {
  PolicyConfig pc;
  pc.max_emitters = c.max_emitters;
  pc.model = c.model;
  pc.sigma_rad = c.sigma_rad > 0 ? c.sigma_rad : kDefaultSigmaRad;
  pc.emitters_are_estimated = c.estimation == Estimation::cooperative;
  pc.history = c.estimation == Estimation::cooperative && c.keep_history;
  pc.drift_m = c.drift_m;
  pc.rotate_candidates = c.rotate_candidates;
  return pc;
}

AdjustmentController::AdjustmentController(Formation formation, AdjustmentConfig config)
    : formation_(std::move(formation)), config_(std::move(config)), estimator_(formation_, config_) {
  if (config_.trusted.empty()) config_.trusted = {formation_.origin_id(), formation_.axis_id()};
  if (config_.initial_uncertainty_m <= 0.0) config_.initial_uncertainty_m = 0.1 * formation_.spacing_m();
  for (const Slot& s : formation_.slots()) belief_[s.id] = initial_belief(s.id);
  policy_ = make_emitter_policy(config_.policy, formation_, policy_config(config_));
}

DroneBelief AdjustmentController::initial_belief(int drone) const {
  DroneBelief b;
  b.position = *formation_.slot(drone);  // a drone believes it sits on its slot until measured
  b.trusted = std::find(config_.trusted.begin(), config_.trusted.end(), drone) != config_.trusted.end();
  const double u = b.trusted ? 0.0 : config_.initial_uncertainty_m;
  b.covariance = Eigen::Matrix2d::Identity() * u * u;
  b.last_error_m = b.trusted ? 0.0 : 1e300;
  b.moved_since_fix = !b.trusted;
  return b;
}

void AdjustmentController::remove_drone(int drone) { belief_.erase(drone); }

void AdjustmentController::restore_belief(int drone, const DroneBelief& belief) {
  const auto it = belief_.find(drone);
  if (it == belief_.end() || it->second.trusted) return;  // a reference is its slot, whatever was saved
  it->second = belief;
  it->second.trusted = false;
}

void AdjustmentController::add_drone(int drone) {
  if (formation_.slot(drone) && !belief_.count(drone)) belief_[drone] = initial_belief(drone);
}

bool AdjustmentController::settled(const DroneBelief& b) const {
  if (b.trusted || b.last_error_m < config_.tolerance_m) return true;
  return config_.quiet_below_m > 0 && b.last_fix_round >= 0 && std::sqrt(b.covariance.trace()) < config_.quiet_below_m;
}

bool AdjustmentController::quiet_after(int periods) const {
  const double grown = 2.0 * config_.drift_m * config_.drift_m * periods;  // trace of periods·drift²·I
  return config_.quiet_below_m > 0 && std::all_of(belief_.begin(), belief_.end(), [&](const auto& kv) {
           const DroneBelief& b = kv.second;
           return b.trusted || (b.last_fix_round >= 0 && std::sqrt(b.covariance.trace() + grown) < config_.quiet_below_m);
         });
}

void AdjustmentController::drift(int periods) {
  if (!(config_.drift_m > 0.0) || periods <= 0) return;
  for (auto& [id, b] : belief_)
    if (!b.trusted) b.covariance += config_.drift_m * config_.drift_m * periods * Eigen::Matrix2d::Identity();
}

bool AdjustmentController::filtered() const { return policy_config(config_).history; }

double AdjustmentController::effective_sigma() const { return policy_config(config_).sigma_rad; }

std::vector<int> AdjustmentController::schedule(int round) {
  std::vector<int> emitters = policy_->select(round, belief_);
  for (int id : emitters) {
    belief_[id].last_emit_round = round;
    ++belief_[id].emissions;
  }
  return emitters;
}

void AdjustmentController::command(int round, const DroneEstimate& e, RoundOutcome& out, bool confirmed) {
  const auto it = belief_.find(e.drone);
  if (it == belief_.end()) return;  // not (or no longer) planned with
  DroneBelief& b = it->second;
  out.assessed.push_back(e);
  // Integrity first: an estimate whose protection level exceeds the alert limit, or whose fault was
  // detected and not excluded, moves nobody.
  if (e.integrity == positioning::IntegrityState::alert) {
    ++out.alerts;
    return;
  }
  if (e.integrity == positioning::IntegrityState::unavailable) {
    ++out.unavailable;
    return;
  }
  // A fix far outside what the drone's belief allows is an outlier (a mirror image, a local minimum),
  // not a reason to fly across the formation: reject it and count it. Unless the belief is what is
  // wrong (a drone moved on an undetected fault): a second fix in a row that contradicts it and
  // agrees with the first (the two within their protection levels of each other; the drone was not
  // moved in between) re-acquires the drone from the fixes instead of rejecting it for ever.
  if (!b.trusted && (e.position - b.position).norm() > plausible_radius(formation_, b)) {
    const bool agrees = b.contradicted > 0 && (e.position - b.contradicting).norm() <= b.contradicting_pl + e.protection_level_m;
    if (!agrees) {
      ++b.contradicted;
      b.contradicting = e.position;
      b.contradicting_pl = e.protection_level_m;
      ++out.rejected["implausible_fix"];
      return;
    }
    b.position = e.position;
    b.covariance = e.covariance;
    b.fine_rounds = 0;
    out.reacquired.push_back(e.drone);
  }
  b.contradicted = 0;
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
  const double noise = config_.sigma_rad > 0 ? std::sqrt(e.covariance.trace()) : 0.0;
  double gain = config_.gain;
  if (error.norm() > 3.0 * noise) {
    b.fine_rounds = 0;
  } else if (filtered()) {
    // The estimate already fuses every round (the estimator's history): within noise it is the best
    // guess there is, so the whole remaining error is commanded, and the belief is as good as the fix.
    gain = 1.0;
  } else {
    // Fixes from one round (or a short window) only: within noise, average. The n-th fine fix moves
    // by 1/(n+1) of its error, so the slot error shrinks like σ/√n instead of staying at one fix's noise.
    ++b.fine_rounds;
    gain = 1.0 / (b.fine_rounds + 1.0);
  }
  const Vec2 displacement = gain * error;
  out.commands.push_back({e.drone, displacement});
  // (Eigen vectors are not zeroed by default construction: insert zero explicitly.)
  commanded_total_.try_emplace(e.drone, Vec2::Zero()).first->second += displacement;
  b.position = e.position + displacement;
  b.covariance = e.covariance / (b.fine_rounds + 1.0);
}

RoundOutcome AdjustmentController::apply(const RoundEstimates& estimates) {
  RoundOutcome out;
  out.rejected = estimates.rejected;
  out.cooperative = estimates.cooperative;
  for (const auto& [id, n] : estimates.outliers) out.outliers += n;
  for (const DroneFix& f : estimates.fixes) command(estimates.round, f.estimate, out, f.confirmed);
  // Converged when every untrusted drone's latest fix puts it within tolerance of its slot, or its
  // predicted error below the emission-control target.
  out.converged = std::all_of(belief_.begin(), belief_.end(), [&](const auto& kv) { return settled(kv.second); });
  return out;
}

RoundOutcome AdjustmentController::update(const RoundMeasurements& round) {
  RoundMeasurements m = round;
  for (const auto& [id, b] : belief_) m.odometry.try_emplace(id, commanded_total_.try_emplace(id, Vec2::Zero()).first->second);
  return apply(estimator_.estimate(m, belief_));
}

}  // namespace swarm::control
