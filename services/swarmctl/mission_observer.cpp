#include "mission_observer.hpp"

#include "swarm/dds/convert.hpp"
#include "swarm/sim/scoring.hpp"

namespace swarm::cli {

MissionObserver::MissionObserver(control::Formation formation, std::chrono::milliseconds pose_grace, bool score_integrity)
    : formation_(std::move(formation)), pose_grace_(pose_grace), score_integrity_(score_integrity) {}

void MissionObserver::on_status(const msg::FormationStatus& s) {
  const int round = static_cast<int>(s.round());
  if (round < next_round_ || statuses_.count(round)) return;
  statuses_[round] = {s, Clock::now()};
}

void MissionObserver::on_truth(const msg::GroundTruth& g) {
  if (g.emitting()) return;  // a signal, not a round's pose
  poses_[static_cast<int>(g.round())][g.drone()] = Eigen::Vector2d(g.x(), g.y());
}

bool MissionObserver::poses_complete(const msg::FormationStatus& status, int round) const {
  const auto poses = poses_.find(round);
  for (const auto& d : status.drones()) {
    if (d.state() != msg::DRONE_OK && d.state() != msg::DRONE_UNLOCATED) continue;
    if (poses == poses_.end() || !poses->second.count(d.drone())) return false;
  }
  return true;
}

std::map<int, Eigen::Vector2d> MissionObserver::positions_at(int round) const {
  // Each drone's latest pose up to `round` (a lost drone stays where it was last seen).
  std::map<int, Eigen::Vector2d> out;
  for (auto it = poses_.begin(); it != poses_.end() && it->first <= round; ++it)
    for (const auto& [id, p] : it->second) out[id] = p;
  return out;
}

std::optional<sim::RoundRecord> MissionObserver::next() {
  if (next_round_ == 0) {
    // The initial state: the drones round 1 counts on have published their initial pose (it is
    // TRANSIENT_LOCAL, but reaches us only once we matched them, maybe after the formation did).
    const auto first = statuses_.lower_bound(1);
    if (first == statuses_.end()) return std::nullopt;
    if (!poses_complete(first->second.status, 0) && Clock::now() - first->second.arrived < 4 * pose_grace_) return std::nullopt;  // no drone died yet: wait longer
    sim::RoundRecord r;
    r.round = 0;
    r.positions = positions_at(0);
    r.score = sim::score(formation_, r.positions);
    statuses_.erase(0);
    next_round_ = 1;
    return r;
  }
  auto it = statuses_.find(next_round_);
  if (it == statuses_.end()) {
    // A later round's status is in: this round's never will be. The topic keeps the latest status
    // only (KEEP_LAST 1) and delivers in order, so on a lossy link a status not yet repaired when the
    // next one is written is gone (waiting for it, the scorer would wait until the formation had
    // ended). The round is skipped and named.
    it = statuses_.upper_bound(next_round_);
    if (it == statuses_.end()) return std::nullopt;
    for (int round = next_round_; round < it->first; ++round) skipped_.push_back(round);
    next_round_ = it->first;
  }
  const msg::FormationStatus& s = it->second.status;
  // Every drone that took part publishes its pose after flying its command of the round.
  if (!poses_complete(s, next_round_) && Clock::now() - it->second.arrived < pose_grace_) return std::nullopt;
  sim::RoundRecord r;
  r.round = next_round_;
  r.emitters.assign(s.emitters().begin(), s.emitters().end());
  r.positions = positions_at(next_round_);
  r.score = sim::score(formation_, r.positions);
  r.emissions_total = static_cast<int>(s.emissions_total());
  r.max_estimated_error_m = s.max_estimated_error_m();
  r.rejected = static_cast<int>(s.unlocated());
  r.cooperative = s.cooperative();
  r.outliers = static_cast<int>(s.outliers());
  r.reacquired.assign(s.reacquired().begin(), s.reacquired().end());
  if (score_integrity_ && !r.emitters.empty()) {
    const auto measured_at = positions_at(next_round_ - 1);
    for (const auto& d : s.drones()) {
      const auto at = measured_at.find(d.drone());
      if (!d.assessed() || at == measured_at.end()) continue;
      r.integrity.push_back({d.drone(), (Eigen::Vector2d(d.fix().x(), d.fix().y()) - at->second).norm(), d.protection_level_m(), dds::from_msg(d.integrity())});
    }
  }
  last_phase_ = s.phase();
  last_states_.clear();
  for (const auto& d : s.drones()) last_states_[d.drone()] = d.state();
  statuses_.erase(it);
  ++next_round_;
  return r;
}

}  // namespace swarm::cli
