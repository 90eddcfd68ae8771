#pragma once
// Integrity scored against the truth (outside the firewall): every estimate is a point of the Stanford
// diagram, its protection level (PL) against its true error (PE), counted in the diagram's regions
// against the alert limit (AL):
//   nominal        PE < PL ≤ AL, the estimate ok
//   misleading     PL < PE while ok (MI; hazardously misleading, HMI, when PE ≥ AL as well)
//   unavailable    PL > AL (not acted on)
//   alert          a fault detected and not excluded (not acted on)
// The misleading rate is what the configured integrity risk promises to bound.

#include "swarm/sim/mission.hpp"

#include <vector>

namespace swarm::sim {

struct IntegrityTally {
  long estimates = 0;
  long ok = 0;
  long unavailable = 0;
  long alerts = 0;
  long misleading = 0;
  long hazardous = 0;               // misleading with PE ≥ AL
  double worst_error_over_pl = 0.0;  // over ok estimates
  double worst_ok_error_m = 0.0;

  void add(const IntegritySample& s, double alert_limit_m);
  void add(const RoundRecord& r, double alert_limit_m);
  void add(const IntegrityTally& other);
  // ok estimates over all: the share of estimates the formation could act on.
  [[nodiscard]] double availability() const { return estimates ? static_cast<double>(ok) / static_cast<double>(estimates) : 0.0; }
  // The one-sided 95 % upper bound on the misleading rate (exact binomial, Clopper-Pearson).
  [[nodiscard]] double misleading_rate_bound() const;
};

}  // namespace swarm::sim
