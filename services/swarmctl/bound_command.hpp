#pragma once
// `swarmctl analyze bound SCENARIO`: the multi-round Cramér-Rao bound of every drone's final position
// for the mission as it was flown (sim::mission_bound), next to the error that mission ended with.
// And the per-drone accuracy table `simulate --runs` prints: each drone's final RMSE over the runs
// beside the root mean square of its bound, and their ratio.

#include "swarm/sim/bound.hpp"
#include "swarm/sim/mission.hpp"

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <map>
#include <optional>
#include <string>

namespace swarm::cli {

struct BoundOptions {
  std::string scenario_path;
  sim::MissionOverrides overrides;
  bool json = false;
};

int run_analyze_bound(const BoundOptions& options, std::ostream& out, std::ostream& err);

// The scenario at `path` for an analysis of adjustment missions, or nullopt with the reason on `err`
// ("swarmctl analyze COMMAND: ...", a flying scenario included).
std::optional<scenario::Scenario> load_adjustment_scenario(const std::string& path, const std::string& command, std::ostream& err);

// Per drone, over Monte Carlo runs: Σ|final − slot|² and Σ bound².
class DroneAccuracy {
 public:
  void add(const sim::MissionResult& mission, const sim::MissionBound& bound);
  [[nodiscard]] bool empty() const { return drones_.empty(); }  // no run had a bound (σ = 0)
  [[nodiscard]] double worst_ratio() const;  // max over drones of RMSE / bound
  // sqrt(Σ error² / Σ bound²) over all drones and runs: with few runs per drone the worst ratio is
  // mostly the sampling noise of the largest of many estimates; this one is not.
  [[nodiscard]] double overall_ratio() const;
  void print(std::ostream& out) const;
  [[nodiscard]] nlohmann::ordered_json json() const;

 private:
  struct Sums {
    double error_sq = 0, bound_sq = 0;
    int runs = 0;
  };
  std::map<int, Sums> drones_;
};

}  // namespace swarm::cli
