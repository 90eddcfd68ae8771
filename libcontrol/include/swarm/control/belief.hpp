#pragma once
// What the controller believes about every drone: a position in the formation frame and how well it
// is established. Built from measurements and commands only.

#include "swarm/positioning/measurement.hpp"

#include <Eigen/Core>
#include <map>

namespace swarm::control {

struct DroneBelief {
  positioning::Vec2 position = positioning::Vec2::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  bool trusted = false;       // a reference: exact by definition
  int last_fix_round = -1;    // the last round in which it was located
  int last_emit_round = -1;   // the last round in which it emitted
  int emissions = 0;
  double last_error_m = 1e300;  // |slot - estimate| at its last fix
  int fine_rounds = 0;        // consecutive fixes within noise of the slot (averaging gain 1/(n+1))
  bool moved_since_fix = true;  // commanded to move after its last fix: its slot is not yet confirmed
  // Integrity-ok fixes in a row that contradicted this belief (beyond its plausible radius), and the
  // last of them: two that agree with each other re-acquire the drone (the belief was wrong).
  int contradicted = 0;
  positioning::Vec2 contradicting = positioning::Vec2::Zero();
  double contradicting_pl = 0.0;  // its protection level
};

using SwarmBelief = std::map<int, DroneBelief>;

}  // namespace swarm::control
