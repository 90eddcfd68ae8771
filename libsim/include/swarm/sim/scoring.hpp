#pragma once
// Scoring against truth: the only place where true positions meet the slots. Positions are given in
// the formation frame of the true references.

#include "swarm/control/formation.hpp"

#include <map>
#include <optional>

namespace swarm::sim {

struct FormationScore {
  double max_slot_error_m = 0.0;
  double rms_slot_error_m = 0.0;
  int worst_drone = -1;
  std::optional<double> radius_spread_m;    // circle and hexagon: max - min distance to the centre
  std::optional<double> max_gap_error_deg;  // circle and hexagon: worst deviation of a gap from 360°/n
};

FormationScore score(const control::Formation& formation, const std::map<int, Eigen::Vector2d>& positions);

}  // namespace swarm::sim
