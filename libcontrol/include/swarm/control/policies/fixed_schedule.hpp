#pragma once
// The emitter policy "fixed-schedule": a rotation that ignores the beliefs, for comparison.

#include "swarm/control/emitter_policy.hpp"

namespace swarm::control {

// A fixed rotation through the non-origin drones in id order, K at a time.
class FixedSchedulePolicy final : public EmitterPolicy {
 public:
  FixedSchedulePolicy(const Formation& formation, int max_emitters);
  std::vector<int> select(int round, const SwarmBelief& belief) override;
  [[nodiscard]] const char* name() const override { return "fixed-schedule"; }

 private:
  int origin_;
  std::vector<int> others_;
  int k_;
};

}  // namespace swarm::control
