#pragma once
// The scorer of a DDS mission: it reads the formation's status and the simulated drones' true poses
// (sim/ground_truth) and turns each round into the same RoundRecord `swarmctl simulate` reports.
// It belongs to the simulator's side of the firewall: scoring against truth happens here, never in
// positioning or formation.

#include "swarm/control/formation.hpp"
#include "swarm/msg/swarm.h"
#include "swarm/sim/mission.hpp"

#include <chrono>
#include <map>
#include <optional>
#include <vector>

namespace swarm::cli {

class MissionObserver {
 public:
  using Clock = std::chrono::steady_clock;
  // `score_integrity`: each round's estimates are scored against where the drones were when they
  // measured, the poses they published after the round before; with drift they moved since (unseen),
  // so a drifting scenario is not scored.
  explicit MissionObserver(control::Formation formation, std::chrono::milliseconds pose_grace = std::chrono::milliseconds(1500),
                           bool score_integrity = true);

  void on_status(const msg::FormationStatus& s);
  void on_truth(const msg::GroundTruth& g);

  // The next round whose status and poses are in (or whose poses are overdue), in order.
  std::optional<sim::RoundRecord> next();
  // The phase of the last round handed out by next().
  [[nodiscard]] std::optional<msg::FormationPhase> last_phase() const { return last_phase_; }
  [[nodiscard]] const std::map<int, msg::DroneState>& last_states() const { return last_states_; }
  // Rounds whose status never came (a later one did): not scored.
  [[nodiscard]] const std::vector<int>& skipped() const { return skipped_; }

 private:
  struct Status {
    msg::FormationStatus status;
    Clock::time_point arrived;
  };
  std::map<int, Eigen::Vector2d> positions_at(int round) const;
  // Every drone `status` counts on (ok or unlocated) has published its pose of `round`.
  [[nodiscard]] bool poses_complete(const msg::FormationStatus& status, int round) const;

  control::Formation formation_;
  std::chrono::milliseconds pose_grace_;
  bool score_integrity_;
  std::map<int, Status> statuses_;                      // by round
  std::map<int, std::map<int, Eigen::Vector2d>> poses_;  // round → drone → true position (after the round)
  int next_round_ = 0;
  std::optional<msg::FormationPhase> last_phase_;
  std::map<int, msg::DroneState> last_states_;
  std::vector<int> skipped_;
};

}  // namespace swarm::cli
