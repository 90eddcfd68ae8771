#include "emissions_command.hpp"

#include "bound_command.hpp"
#include "swarm/positioning/percentile.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <ostream>

namespace swarm::cli {

int run_analyze_emissions(const EmissionsOptions& options, std::ostream& out, std::ostream& err) {
  const auto loaded = load_adjustment_scenario(options.scenario_path, "emissions", err);
  if (!loaded) return 2;
  const scenario::Scenario& s = *loaded;
  const std::uint64_t base_seed = options.overrides.seed.value_or(s.simulation().seed());
  if (!options.json) {
    const int watch = s.mission().stop().keep_station_rounds();
    out << fmt::format("scenario {}: {} runs per target (seeds {}..{}), at most {} rounds{}\n"
                       "quiet below (m)  rounds  emissions  predicted (m)  bound (m)  measured mean (m)  measured p95 (m)\n",
                       s.mission().name(), options.runs, base_seed, base_seed + static_cast<std::uint64_t>(options.runs) - 1,
                       options.overrides.max_rounds.value_or(s.mission().stop().max_rounds()),
                       watch > 0 ? fmt::format(" to converge, then {} periods keeping station (rounds: every period, silent ones included; "
                                               "off: no emission control, so no watch either: rounds until max_rounds)",
                                               watch)
                                 : "");
  }
  for (double target : options.targets) {
    double rounds = 0, emissions = 0, predicted = 0, bound = 0;
    std::vector<double> finals;
    for (int k = 0; k < options.runs; ++k) {
      sim::MissionOverrides o = options.overrides;
      o.seed = base_seed + static_cast<std::uint64_t>(k);
      o.quiet_below_m = target;
      const sim::MissionResult m = sim::run_adjustment_mission(s, o);
      rounds += static_cast<double>(m.rounds_used) / options.runs;
      emissions += static_cast<double>(m.emissions_total) / options.runs;
      predicted += m.predicted_max_m / options.runs;
      bound += sim::mission_bound(s, m, o).max_m / options.runs;
      finals.push_back(m.rounds.back().score.max_slot_error_m);
    }
    double measured = 0;
    for (double f : finals) measured += f / options.runs;
    const double p95 = positioning::percentile(finals, 0.95);
    if (options.json) {
      out << nlohmann::ordered_json{{"quiet_below_m", target},     {"runs", options.runs},          {"rounds_mean", rounds},
                                    {"emissions_mean", emissions}, {"predicted_max_m", predicted}, {"bound_max_m", bound},
                                    {"final_max_slot_error_m", {{"mean", measured}, {"p95", p95}}}}
                 .dump()
          << "\n";
    } else {
      out << fmt::format("{:>15}  {:>6.2f}  {:>9.1f}  {:>13.4f}  {:>9.4f}  {:>17.4f}  {:>16.4f}\n", target > 0 ? fmt::format("{:g}", target) : "off",
                         rounds, emissions, predicted, bound, measured, p95);
    }
  }
  return 0;
}

}  // namespace swarm::cli
