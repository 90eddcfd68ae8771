#pragma once
// `swarmctl run` on a flying scenario, the scorer's side of the firewall: the simulated drones' true
// poses after every control step (sim/ground_truth) scored in the leader's true track frame, exactly
// as the offline flight scores them (sim::FlightScorer), and the formation's statuses for its phase.

#include "swarm/msg/swarm.h"
#include "swarm/scenario/scenario.pb.h"
#include "swarm/sim/flight.hpp"

#include <map>
#include <set>

namespace swarm::cli {

class FlightObserver {
 public:
  explicit FlightObserver(const scenario::Scenario& s);
  void on_truth(const msg::GroundTruth& g);
  void on_status(const msg::FormationStatus& st);
  [[nodiscard]] msg::FormationPhase last_phase() const { return phase_; }
  [[nodiscard]] int rounds() const { return rounds_; }
  [[nodiscard]] int steps_seen() const { return poses_.empty() ? 0 : poses_.rbegin()->first; }
  // Lost in the latest status, and lost at some time but flown again since (back: its link came
  // back, or its agent was restarted).
  [[nodiscard]] const std::set<int>& lost() const { return lost_; }
  [[nodiscard]] std::set<int> back() const;
  // Poses of drones never lost that did not reach this scorer: a step missing one is scored over
  // the others, so a figure with any missing is not the flight's (a lossy or saturated host).
  [[nodiscard]] int poses_missing() const;
  // The PID flight as flown: every step whose poses arrived, scored.
  [[nodiscard]] sim::FlightResult result() const;

 private:
  struct Pose {
    Eigen::Vector3d position;
    double yaw = 0.0;
  };
  scenario::Scenario scenario_;
  control::Formation formation_;
  std::map<int, std::map<int, Pose>> poses_;  // step → drone → pose at the start of that step
  msg::FormationPhase phase_ = msg::PHASE_WAITING_FOR_DRONES;
  int rounds_ = 0;
  int emissions_ = 0;
  std::set<int> lost_, ever_lost_;
};

}  // namespace swarm::cli
