#include "round_report.hpp"

#include <fmt/format.h>

#include <ostream>

namespace swarm::cli {
namespace {

std::string emitter_list(const std::vector<int>& emitters) {
  std::string s;
  for (int id : emitters) s += fmt::format("{}FY{:02d}", s.empty() ? "" : " ", id);
  return s;
}

std::string optional_cell(const std::optional<double>& v, const char* fmtspec) {
  return v ? fmt::format(fmt::runtime(fmtspec), *v) : std::string("-");
}

}  // namespace

nlohmann::ordered_json round_json(const sim::RoundRecord& r) {
  nlohmann::ordered_json j;
  j["round"] = r.round;
  j["emitters"] = r.emitters;
  j["max_slot_error_m"] = r.score.max_slot_error_m;
  j["rms_slot_error_m"] = r.score.rms_slot_error_m;
  j["radius_spread_m"] = r.score.radius_spread_m ? nlohmann::ordered_json(*r.score.radius_spread_m) : nullptr;
  j["max_gap_error_deg"] = r.score.max_gap_error_deg ? nlohmann::ordered_json(*r.score.max_gap_error_deg) : nullptr;
  j["emissions_total"] = r.emissions_total;
  j["estimated_max_error_m"] = r.max_estimated_error_m;
  j["unlocated"] = r.rejected;
  if (!r.rejected_by_code.empty()) j["unlocated_by_code"] = r.rejected_by_code;
  j["outliers"] = r.outliers;
  return j;
}

std::string table_header() {
  return fmt::format("{:>5}  {:<22} {:>13} {:>13} {:>13} {:>11} {:>9} {:>8}\n", "round", "emitters", "max slot (m)", "rms slot (m)", "r spread (m)",
                     "gap (deg)", "emissions", "outliers");
}

std::string table_row(const sim::RoundRecord& r) {
  return fmt::format("{:>5}  {:<22} {:>13.3e} {:>13.3e} {:>13} {:>11} {:>9} {:>8}\n", r.round, r.round == 0 ? "(initial)" : emitter_list(r.emitters),
                     r.score.max_slot_error_m, r.score.rms_slot_error_m, optional_cell(r.score.radius_spread_m, "{:.3e}"),
                     optional_cell(r.score.max_gap_error_deg, "{:.2e}"), r.emissions_total, r.outliers);
}

std::string final_line(bool converged, int rounds, int emissions, const sim::FormationScore& last) {
  return fmt::format("{} after {} round(s), {} emissions: max slot error {:.3e} m (FY{:02d}), rms {:.3e} m\n",
                     converged ? "converged" : "NOT converged", rounds, emissions, last.max_slot_error_m, last.worst_drone,
                     last.rms_slot_error_m);
}

void print_table(const sim::MissionResult& m, std::ostream& out) {
  out << fmt::format("scenario {}: {}, policy {}, {} estimation{}\n", m.scenario, m.formation.describe(), m.policy, m.estimation,
                     m.snapshots_per_round > 1 ? fmt::format(", {} measurement snapshots per round", m.snapshots_per_round) : "");
  out << table_header();
  for (const sim::RoundRecord& r : m.rounds) out << table_row(r);
  out << final_line(m.converged, m.rounds_used, m.emissions_total, m.rounds.back().score);
}

}  // namespace swarm::cli
