#include "swarm/control/policies/fixed_schedule.hpp"

#include <algorithm>

namespace swarm::control {

FixedSchedulePolicy::FixedSchedulePolicy(const Formation& formation, int max_emitters)
    : origin_(formation.origin_id()), k_(max_emitters) {
  for (int id : formation.ids())
    if (id != origin_) others_.push_back(id);
  std::sort(others_.begin(), others_.end());
}

std::vector<int> FixedSchedulePolicy::select(int round, const SwarmBelief& belief) {
  std::vector<int> out{origin_};
  // The rotation over the drones still planned with: a lost drone drops out of it. (An empty belief,
  // as the flight mission passes, plans with everyone.)
  std::vector<int> others;
  for (int id : others_)
    if (belief.empty() || belief.count(id)) others.push_back(id);
  const int n = static_cast<int>(others.size());
  for (int i = 0; i < k_ && i < n; ++i) out.push_back(others[((round - 1) * k_ + i) % n]);
  return out;
}

}  // namespace swarm::control
