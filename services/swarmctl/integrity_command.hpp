#pragma once
// `swarmctl analyze integrity SCENARIO --runs N`: every estimate of N seeded missions scored against
// the truth, on a Stanford diagram (protection level against error, the regions counted against the
// alert limit), with availability and the measured misleading rate beside the configured risk.

#include "swarm/sim/mission.hpp"

#include <iosfwd>
#include <string>
#include <vector>

namespace swarm::cli {

struct IntegrityOptions {
  std::string scenario_path;
  sim::MissionOverrides overrides;
  int runs = 100;
  std::string plot_path;  // the Stanford diagram as SVG
  bool json = false;
};

int run_analyze_integrity(const IntegrityOptions& options, std::ostream& out, std::ostream& err);

// The Stanford diagram of these samples: a log-log 2-D histogram of (PL, error), log-scaled counts,
// the lines error = PL, PL = AL and error = AL. Alerts have no point (nothing was claimed).
std::string render_stanford_svg(const std::vector<sim::IntegritySample>& samples, double alert_limit_m, const std::string& title);

}  // namespace swarm::cli
