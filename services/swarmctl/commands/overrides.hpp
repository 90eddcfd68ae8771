#pragma once
// The scenario overrides the offline commands share (simulate, analyze bound/integrity/emissions):
// each command registers the ones it takes, and the ones given go into its sim::MissionOverrides.

#include "swarm/sim/mission.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

namespace swarm::cli {

struct OverrideOptions {
  // Which flags a command takes, and what its --seed and --rounds mean for it.
  bool seed = true, sigma = false, outliers = false, rounds = false;
  std::string seed_help = "Random seed (default: the scenario's)";
  std::string rounds_help = "Rounds to fly (default: the scenario's max_rounds)";
};

class Overrides {
 public:
  void add_to(CLI::App& cmd, const OverrideOptions& which);
  // The flags given on the command line, into `out` (the others keep the scenario's values).
  void apply(sim::MissionOverrides& out) const;

 private:
  std::uint64_t seed_ = 0;
  double sigma_deg_ = 0, outlier_fraction_ = 0, outlier_deg_ = 0;
  int rounds_ = 0;
  CLI::Option *seed_opt_ = nullptr, *sigma_opt_ = nullptr, *fraction_opt_ = nullptr, *deg_opt_ = nullptr, *rounds_opt_ = nullptr;
};

}  // namespace swarm::cli
