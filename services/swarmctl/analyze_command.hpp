#pragma once
// `swarmctl analyze unknown-emitters`: contest task 2 with evidence. For every receiver on the circle
// and every placement of the anonymous emitters, is the true assignment the unique one that fits the
// angles (within noise), with and without the receiver's own-slot prior?

#include <iosfwd>
#include <string>
#include <vector>

namespace swarm::cli {

struct AnalyzeOptions {
  std::vector<int> extra{1, 2, 3};  // numbers of anonymous emitters besides FY00 and FY01
  double deviation_m = 0.0;         // receivers displaced this far from their slots (seeded direction)
  double sigma_deg = 0.0;           // angle noise (0: noise-free, gate at 1e-6 rad)
  bool bearings = false;            // measurement model
  bool json = false;
  unsigned seed = 1;
};

int run_analyze_unknown_emitters(const AnalyzeOptions& options, std::ostream& out);

}  // namespace swarm::cli
