#include "swarm/sim/scoring.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace swarm::sim {

FormationScore score(const control::Formation& formation, const std::map<int, Eigen::Vector2d>& positions) {
  FormationScore s;
  double sum_sq = 0.0;
  int n = 0;
  for (const control::Slot& slot : formation.slots()) {
    const auto it = positions.find(slot.id);
    if (it == positions.end()) continue;
    const double e = (it->second - slot.position).norm();
    if (s.worst_drone < 0 || e > s.max_slot_error_m) {
      s.max_slot_error_m = e;
      s.worst_drone = slot.id;
    }
    sum_sq += e * e;
    ++n;
  }
  s.rms_slot_error_m = n ? std::sqrt(sum_sq / n) : 0.0;

  // A ring around the origin drone (circle, hexagon): how evenly it is held too.
  if (!(formation.radius_m() > 0.0)) return s;
  const auto centre = positions.find(formation.origin_id());
  if (centre == positions.end()) return s;
  std::vector<double> radii, angles;
  for (const auto& [id, p] : positions) {
    if (id == formation.origin_id()) continue;
    const Eigen::Vector2d d = p - centre->second;
    radii.push_back(d.norm());
    angles.push_back(std::atan2(d.y(), d.x()));
  }
  if (radii.size() < 2) return s;
  s.radius_spread_m = *std::max_element(radii.begin(), radii.end()) - *std::min_element(radii.begin(), radii.end());
  std::sort(angles.begin(), angles.end());
  const double ideal = 360.0 / static_cast<double>(angles.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    double gap = (i + 1 < angles.size() ? angles[i + 1] : angles[0] + 2.0 * std::numbers::pi) - angles[i];
    worst = std::max(worst, std::abs(gap * 180.0 / std::numbers::pi - ideal));
  }
  s.max_gap_error_deg = worst;
  return s;
}

}  // namespace swarm::sim
