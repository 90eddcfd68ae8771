#include "simulate_command.hpp"

#include "bound_command.hpp"
#include "flight_plot_svg.hpp"
#include "flight_report.hpp"
#include "plot_svg.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/positioning/percentile.hpp"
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

using positioning::percentile;

// Flying scenarios: the PID run and, for comparison, the same flight (same seed, same noise) without
// correction.
int run_flight(const scenario::Scenario& s, const SimulateOptions& options, std::ostream& out, std::ostream& err) {
  const std::uint64_t base_seed = options.overrides.seed.value_or(s.simulation().seed());
  if (options.runs > 1) {
    std::vector<double> rms_pid, rms_none;
    int beating = 0, settle_misses = 0;
    for (int k = 0; k < options.runs; ++k) {
      sim::MissionOverrides o = options.overrides;
      o.seed = base_seed + static_cast<std::uint64_t>(k);
      const sim::FlightResult pid = sim::run_flight_mission(s, o, true);
      const sim::FlightResult none = sim::run_flight_mission(s, o, false);
      rms_pid.push_back(pid.rms_error_m);
      rms_none.push_back(none.rms_error_m);
      beating += pid_beats_none_every_leg(pid, none) ? 1 : 0;
      for (std::size_t l = 1; l < pid.legs.size(); ++l) settle_misses += pid.legs[l].settling_s.value_or(1e9) > 10.0 ? 1 : 0;
    }
    double mean = 0, none_mean = 0;
    for (int k = 0; k < options.runs; ++k) {
      mean += rms_pid[k] / options.runs;
      none_mean += rms_none[k] / options.runs;
    }
    const double p95 = percentile(rms_pid, 0.95), worst = *std::max_element(rms_pid.begin(), rms_pid.end());
    if (options.json) {
      nlohmann::ordered_json j;
      j["flying"] = true;
      j["runs"] = options.runs;
      j["rms_pid_m"] = {{"mean", mean}, {"p95", p95}, {"worst", worst}};
      j["rms_none_m_mean"] = none_mean;
      j["runs_pid_beats_none_every_leg"] = beating;
      j["manoeuvres_settling_after_10_s"] = settle_misses;
      out << nlohmann::ordered_json{{"monte_carlo", j}}.dump() << "\n";
    } else {
      out << fmt::format("scenario {}: flying, {} runs (seeds {}..{})\n", s.mission().name(), options.runs, base_seed,
                         base_seed + static_cast<std::uint64_t>(options.runs) - 1);
      out << fmt::format("RMS formation error with PID: mean {:.3f} m, p95 {:.3f} m, worst {:.3f} m (without correction: mean {:.3f} m)\n", mean,
                         p95, worst, none_mean);
      out << fmt::format("PID beats no correction on every leg in {}/{} runs; {} manoeuvres settled later than 10 s\n", beating, options.runs,
                         settle_misses);
    }
    return beating == options.runs ? 0 : 1;
  }
  const sim::FlightResult pid = sim::run_flight_mission(s, options.overrides, true);
  const sim::FlightResult none = sim::run_flight_mission(s, options.overrides, false);
  if (options.json) {
    for (const auto& row : flight_leg_rows(pid, none)) out << row.dump() << "\n";
    out << nlohmann::ordered_json{{"summary", flight_summary(pid, none)}}.dump() << "\n";
  } else {
    print_flight_table(fmt::format("scenario {}: flying, {} rounds, {} emissions (seed {})", s.mission().name(), pid.rounds.size(), pid.emissions_total, base_seed),
                       pid, none, out);
  }
  if (!options.plot_path.empty()) {
    std::ofstream svg(options.plot_path);
    if (!svg) {
      err << "swarmctl simulate: cannot write " << options.plot_path << "\n";
      return 2;
    }
    svg << render_flight_svg(pid, none, control::formation_from_spec(s.mission().formation()).origin_id(),
                             fmt::format("swarmctl simulate {} (offline, seed {})", options.scenario_path, base_seed));
    err << "plot written to " << options.plot_path << "\n";
  }
  return pid_beats_none_every_leg(pid, none) ? 0 : 1;
}

}  // namespace

int run_simulate(const SimulateOptions& options, std::ostream& out, std::ostream& err) {
  scenario::Scenario s;
  if (const auto e = control::load_checked_scenario(options.scenario_path, s)) {
    err << "swarmctl simulate: " << e->what() << "\n";
    return 2;
  }
  if (s.mission().has_flight_plan()) return run_flight(s, options, out, err);
  const std::uint64_t base_seed = options.overrides.seed.value_or(s.simulation().seed());

  if (options.runs <= 1) {
    const sim::MissionResult m = sim::run_adjustment_mission(s, options.overrides);
    const positioning::IntegrityParams integrity = control::integrity_params(s.mission());
    sim::IntegrityTally tally;
    for (const sim::RoundRecord& r : m.rounds) tally.add(r, integrity.alert_limit_m);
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
      summary["integrity"] = integrity_json(tally, integrity);
      out << nlohmann::ordered_json{{"summary", summary}}.dump() << "\n";
    } else {
      print_table(m, out);
      out << integrity_line(tally, integrity);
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
  DroneAccuracy accuracy;
  const positioning::IntegrityParams integrity = control::integrity_params(s.mission());
  sim::IntegrityTally tally;
  for (int k = 0; k < options.runs; ++k) {
    sim::MissionOverrides o = options.overrides;
    o.seed = base_seed + static_cast<std::uint64_t>(k);
    const sim::MissionResult m = sim::run_adjustment_mission(s, o);
    finals.push_back(m.rounds.back().score.max_slot_error_m);
    crlbs.push_back(m.final_crlb_max_m);
    rounds.push_back(m.rounds_used);
    converged += m.converged ? 1 : 0;
    accuracy.add(m, sim::mission_bound(s, m, o));
    for (const sim::RoundRecord& r : m.rounds) tally.add(r, integrity.alert_limit_m);
  }
  double mean = 0, crlb_mean = 0, rounds_mean = 0;
  for (int k = 0; k < options.runs; ++k) {
    mean += finals[k] / options.runs;
    crlb_mean += crlbs[k] / options.runs;
    rounds_mean += static_cast<double>(rounds[k]) / options.runs;
  }
  const double p95 = percentile(finals, 0.95);
  const auto worst_at = std::max_element(finals.begin(), finals.end());
  const double worst = *worst_at;
  const std::uint64_t worst_seed = base_seed + static_cast<std::uint64_t>(worst_at - finals.begin());  // to run it again alone
  if (options.json) {
    nlohmann::ordered_json j;
    j["runs"] = options.runs;
    j["converged_runs"] = converged;
    j["final_max_slot_error_m"] = {{"mean", mean}, {"p95", p95}, {"worst", worst}, {"worst_seed", worst_seed}};
    j["final_crlb_max_m_mean"] = crlb_mean;
    j["rounds_mean"] = rounds_mean;
    if (!accuracy.empty()) {
      j["drones"] = accuracy.json();
      j["worst_bound_ratio"] = accuracy.worst_ratio();
      j["overall_bound_ratio"] = accuracy.overall_ratio();
    }
    j["integrity"] = integrity_json(tally, integrity);
    out << nlohmann::ordered_json{{"monte_carlo", j}}.dump() << "\n";
  } else {
    out << fmt::format("scenario {}: {} runs (seeds {}..{}), {} converged, mean {:.2f} rounds\n", s.mission().name(), options.runs, base_seed,
                       base_seed + static_cast<std::uint64_t>(options.runs) - 1, converged, rounds_mean);
    out << fmt::format("final max slot error: mean {:.4f} m, p95 {:.4f} m, worst {:.4f} m (seed {})\n", mean, p95, worst, worst_seed);
    if (crlb_mean > 0) out << fmt::format("one-round CRLB of the final geometry (max over receivers): {:.4f} m\n", crlb_mean);
    out << integrity_line(tally, integrity);
    if (!accuracy.empty()) accuracy.print(out);
  }
  return converged == options.runs ? 0 : 1;
}

}  // namespace swarm::cli
