#include "bound_command.hpp"

#include "swarm/control/scenario_config.hpp"
#include "swarm/scenario/scenario_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>

namespace swarm::cli {
namespace {

double final_error(const sim::MissionResult& m, int drone) {
  const auto slot = m.formation.slot(drone);
  const auto& positions = m.rounds.back().positions;
  const auto it = positions.find(drone);
  return slot && it != positions.end() ? (it->second - *slot).norm() : 0.0;
}

}  // namespace

void DroneAccuracy::add(const sim::MissionResult& mission, const sim::MissionBound& bound) {
  for (const auto& [id, b] : bound.rmse_m) {
    Sums& s = drones_[id];
    const double e = final_error(mission, id);
    s.error_sq += e * e;
    s.bound_sq += b * b;
    ++s.runs;
  }
}

double DroneAccuracy::worst_ratio() const {
  double worst = 0;
  for (const auto& [id, s] : drones_)
    if (s.bound_sq > 0) worst = std::max(worst, std::sqrt(s.error_sq / s.bound_sq));
  return worst;
}

double DroneAccuracy::overall_ratio() const {
  double e = 0, b = 0;
  for (const auto& [id, s] : drones_) {
    e += s.error_sq;
    b += s.bound_sq;
  }
  return b > 0 ? std::sqrt(e / b) : 0.0;
}

void DroneAccuracy::print(std::ostream& out) const {
  out << "drone  final RMSE (m)  multi-round bound (m)  ratio\n";
  for (const auto& [id, s] : drones_) {
    const double rmse = std::sqrt(s.error_sq / s.runs), bound = std::sqrt(s.bound_sq / s.runs);
    out << fmt::format("FY{:02d}   {:>14.4f}  {:>21.4f}  {:>5.2f}\n", id, rmse, bound, bound > 0 ? rmse / bound : 0.0);
  }
  out << fmt::format("worst ratio {:.2f}, all drones together {:.3f}\n", worst_ratio(), overall_ratio());
}

nlohmann::ordered_json DroneAccuracy::json() const {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const auto& [id, s] : drones_) {
    const double rmse = std::sqrt(s.error_sq / s.runs), bound = std::sqrt(s.bound_sq / s.runs);
    rows.push_back({{"drone", id}, {"final_rmse_m", rmse}, {"bound_m", bound}, {"ratio", bound > 0 ? rmse / bound : 0.0}});
  }
  return rows;
}

std::optional<scenario::Scenario> load_adjustment_scenario(const std::string& path, const std::string& command, std::ostream& err) {
  scenario::Scenario s;
  if (const auto e = control::load_checked_scenario(path, s)) {
    err << "swarmctl analyze " << command << ": " << e->what() << "\n";
    return std::nullopt;
  }
  if (s.mission().has_flight_plan()) {
    err << "swarmctl analyze " << command << ": " << path << " is a flying scenario; this analysis is of the adjustment missions\n";
    return std::nullopt;
  }
  return s;
}

int run_analyze_bound(const BoundOptions& options, std::ostream& out, std::ostream& err) {
  const auto loaded = load_adjustment_scenario(options.scenario_path, "bound", err);
  if (!loaded) return 2;
  const scenario::Scenario& s = *loaded;
  const sim::MissionResult m = sim::run_adjustment_mission(s, options.overrides);
  const sim::MissionBound bound = sim::mission_bound(s, m, options.overrides);
  if (bound.rmse_m.empty()) {
    err << "swarmctl analyze bound: no bound: σ is 0 (give --sigma-deg) or the history leaves a drone undetermined\n";
    return 1;
  }
  if (options.json) {
    for (const auto& [id, b] : bound.rmse_m)
      out << nlohmann::ordered_json{{"drone", id}, {"bound_m", b}, {"final_error_m", final_error(m, id)}}.dump() << "\n";
    out << nlohmann::ordered_json{{"summary",
                                   {{"rounds", bound.rounds},
                                    {"emissions_total", m.emissions_total},
                                    {"policy", m.policy},
                                    {"bound_max_m", bound.max_m},
                                    {"final_max_slot_error_m", m.rounds.back().score.max_slot_error_m}}}}
                  .dump()
        << "\n";
    return 0;
  }
  out << fmt::format("scenario {}: {} rounds, {} emissions, policy {}; Cramér-Rao bound of the final positions from every round's measurements\n",
                     s.mission().name(), bound.rounds, m.emissions_total, m.policy);
  out << "drone  bound (m)  final error this run (m)\n";
  for (const auto& [id, b] : bound.rmse_m) out << fmt::format("FY{:02d}   {:>9.4f}  {:>24.4f}\n", id, b, final_error(m, id));
  out << fmt::format("max bound {:.4f} m; final max slot error {:.4f} m\n", bound.max_m, m.rounds.back().score.max_slot_error_m);
  return 0;
}

}  // namespace swarm::cli
