#pragma once
// The information limit of a mission as it was flown: the Cramér-Rao bound of every drone's final
// position given all measurements of all rounds (the emitters actually scheduled, the moves actually
// made, the measurement model and σ), from the Fisher information of the whole history. Truth is used
// (the geometry the measurements were taken in), so this lives with the scoring, outside estimation.

#include "swarm/positioning/measurement.hpp"
#include "swarm/sim/mission.hpp"

#include <map>
#include <vector>

namespace swarm::sim {

struct MissionBound {
  std::map<int, double> rmse_m;  // per untrusted drone: sqrt(trace) of its block of the bound
  double max_m = 0.0;
  int rounds = 0;
};

// Every drone not emitting in a round is taken as a receiver of all that round's emitters
// (`snapshots` times), as the simulator measures; `trusted` are exact. Empty when σ is 0 or the
// history leaves some drone undetermined (then it is absent from rmse_m).
// With drift (σ drift_m per axis and round period, every untrusted drone, unobserved) the positions
// are a random walk between rounds, and the bound is the posterior Cramér-Rao bound of that walk
// (Tichavský et al. 1998; for a random walk the recursion is J ← (J⁻¹ + Q)⁻¹ + I_round): each round's
// Fisher information at its true geometry, the drift added in between, and the periods after the
// last round's measurement added to the end. There `rounds` counts the rounds measured, and a drone
// the rounds leave undetermined leaves the whole bound empty.
MissionBound mission_bound(const MissionResult& mission, positioning::MeasurementModel model, double sigma_rad, const std::vector<int>& trusted,
                           int snapshots = 1, double drift_m = 0.0);

// The same for a mission of scenario `s` run with `overrides`: its model, σ, references and snapshots.
MissionBound mission_bound(const scenario::Scenario& s, const MissionResult& mission, const MissionOverrides& overrides = {});

}  // namespace swarm::sim
