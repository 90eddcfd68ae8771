#include "simulate_command.hpp"

#include "plot_svg.hpp"
#include "round_report.hpp"
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/sim/flight.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <ostream>

namespace swarm::cli {
namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// Flying scenarios: the PID run and, for comparison, the same flight without correction.
int run_flight(const scenario::Scenario& s, const SimulateOptions& options, std::ostream& out) {
  const sim::FlightResult pid = sim::run_flight_mission(s, options.overrides, true);
  const sim::FlightResult none = sim::run_flight_mission(s, options.overrides, false);
  auto legs_json = [](const sim::FlightResult& r) {
    nlohmann::ordered_json legs = nlohmann::ordered_json::array();
    for (const auto& l : r.legs)
      legs.push_back({{"start_s", l.start_s}, {"speed_mps", l.speed_mps}, {"turn_rate_deg_s", l.turn_rate_deg_s},
                      {"peak_rms_error_m", l.peak_rms_error_m},
                      {"settling_s", l.settling_s ? nlohmann::ordered_json(*l.settling_s) : nlohmann::ordered_json()}});
    return legs;
  };
  if (options.json) {
    for (const sim::RoundRecord& r : pid.rounds) out << round_json(r).dump() << "\n";
    nlohmann::ordered_json summary;
    summary["rms_error_pid_m"] = pid.rms_error_m;
    summary["rms_error_uncorrected_m"] = none.rms_error_m;
    summary["settle_threshold_m"] = pid.settle_threshold_m;
    summary["legs_pid"] = legs_json(pid);
    summary["legs_uncorrected"] = legs_json(none);
    summary["rounds"] = static_cast<int>(pid.rounds.size());
    summary["emissions_total"] = pid.emissions_total;
    out << nlohmann::ordered_json{{"summary", summary}}.dump() << "\n";
  } else {
    out << fmt::format("scenario {}: flying, {} rounds, {} emissions\n", s.name(), pid.rounds.size(), pid.emissions_total);
    out << fmt::format("{:>4} {:>8} {:>8} {:>10} | {:>14} {:>12} | {:>14} {:>12}\n", "leg", "start s", "v (m/s)", "turn (°/s)",
                       "PID peak rms", "PID settle", "none peak rms", "none settle");
    for (std::size_t k = 0; k < pid.legs.size(); ++k) {
      auto settle = [](const sim::LegReport& l) { return l.settling_s ? fmt::format("{:.1f} s", *l.settling_s) : std::string("never"); };
      out << fmt::format("{:>4} {:>8.1f} {:>8.1f} {:>10.1f} | {:>12.3f} m {:>12} | {:>12.3f} m {:>12}\n", k + 1, pid.legs[k].start_s,
                         pid.legs[k].speed_mps, pid.legs[k].turn_rate_deg_s, pid.legs[k].peak_rms_error_m, settle(pid.legs[k]),
                         none.legs[k].peak_rms_error_m, settle(none.legs[k]));
    }
    out << fmt::format("RMS formation error over the flight: {:.3f} m with PID, {:.3f} m without correction (settled = RMS below {:.2f} m)\n",
                       pid.rms_error_m, none.rms_error_m, pid.settle_threshold_m);
  }
  return pid.rms_error_m < none.rms_error_m ? 0 : 1;
}

}  // namespace

int run_simulate(const SimulateOptions& options, std::ostream& out, std::ostream& err) {
  scenario::Scenario s;
  if (const auto e = scenario::load_scenario(options.scenario_path, s)) {
    err << "swarmctl simulate: " << e->what() << "\n";
    return 2;
  }
  if (s.has_flight_plan()) {
    if (!options.plot_path.empty() || options.runs > 1) {
      err << "swarmctl simulate: --plot and --runs are not supported for flying scenarios yet\n";
      return 2;
    }
    return run_flight(s, options, out);
  }
  const std::uint64_t base_seed = options.overrides.seed.value_or(s.seed());

  if (options.runs <= 1) {
    const sim::MissionResult m = sim::run_adjustment_mission(s, options.overrides);
    if (options.json) {
      for (const sim::RoundRecord& r : m.rounds) out << round_json(r).dump() << "\n";
      nlohmann::ordered_json summary;
      summary["converged"] = m.converged;
      summary["rounds"] = m.rounds_used;
      summary["max_slot_error_m"] = m.rounds.back().score.max_slot_error_m;
      summary["rms_slot_error_m"] = m.rounds.back().score.rms_slot_error_m;
      summary["emissions_total"] = m.emissions_total;
      summary["policy"] = m.policy;
      summary["estimation"] = m.estimation;
      if (m.snapshots_per_round > 1) summary["snapshots_per_round"] = m.snapshots_per_round;
      if (m.final_crlb_max_m > 0) summary["final_crlb_max_m"] = m.final_crlb_max_m;
      out << nlohmann::ordered_json{{"summary", summary}}.dump() << "\n";
    } else {
      print_table(m, out);
    }
    if (!options.plot_path.empty()) {
      std::ofstream svg(options.plot_path);
      if (!svg) {
        err << "swarmctl simulate: cannot write " << options.plot_path << "\n";
        return 2;
      }
      svg << render_mission_svg(m, fmt::format("swarmctl simulate {} (offline, seed {})", options.scenario_path, base_seed));
      err << "plot written to " << options.plot_path << "\n";
    }
    return m.converged ? 0 : 1;
  }

  // Monte Carlo over seeds base_seed, base_seed + 1, ...
  std::vector<double> finals, crlbs;
  std::vector<int> rounds;
  int converged = 0;
  for (int k = 0; k < options.runs; ++k) {
    sim::MissionOverrides o = options.overrides;
    o.seed = base_seed + static_cast<std::uint64_t>(k);
    const sim::MissionResult m = sim::run_adjustment_mission(s, o);
    finals.push_back(m.rounds.back().score.max_slot_error_m);
    crlbs.push_back(m.final_crlb_max_m);
    rounds.push_back(m.rounds_used);
    converged += m.converged ? 1 : 0;
  }
  double mean = 0, crlb_mean = 0, rounds_mean = 0;
  for (int k = 0; k < options.runs; ++k) {
    mean += finals[k] / options.runs;
    crlb_mean += crlbs[k] / options.runs;
    rounds_mean += static_cast<double>(rounds[k]) / options.runs;
  }
  const double p95 = percentile(finals, 0.95), worst = *std::max_element(finals.begin(), finals.end());
  if (options.json) {
    nlohmann::ordered_json j;
    j["runs"] = options.runs;
    j["converged_runs"] = converged;
    j["final_max_slot_error_m"] = {{"mean", mean}, {"p95", p95}, {"worst", worst}};
    j["final_crlb_max_m_mean"] = crlb_mean;
    j["rounds_mean"] = rounds_mean;
    out << nlohmann::ordered_json{{"monte_carlo", j}}.dump() << "\n";
  } else {
    out << fmt::format("scenario {}: {} runs (seeds {}..{}), {} converged, mean {:.2f} rounds\n", s.name(), options.runs, base_seed,
                       base_seed + static_cast<std::uint64_t>(options.runs) - 1, converged, rounds_mean);
    out << fmt::format("final max slot error: mean {:.4f} m, p95 {:.4f} m, worst {:.4f} m\n", mean, p95, worst);
    if (crlb_mean > 0) out << fmt::format("one-round CRLB of the final geometry (max over receivers): {:.4f} m\n", crlb_mean);
  }
  return converged == options.runs ? 0 : 1;
}

}  // namespace swarm::cli
