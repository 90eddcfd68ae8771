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
  if (!r.emitters.empty()) {
    sim::IntegrityTally t;
    t.add(r, 0.0);  // (the alert limit only splits out the hazardous ones, not reported per round)
    j["integrity"] = {{"estimates", t.estimates}, {"misleading", t.misleading}, {"alerts", t.alerts}, {"unavailable", t.unavailable}};
    if (!r.reacquired.empty()) j["reacquired"] = r.reacquired;
  }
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

nlohmann::ordered_json integrity_json(const sim::IntegrityTally& t, const positioning::IntegrityParams& p) {
  nlohmann::ordered_json j;
  j["estimates"] = t.estimates;
  j["ok"] = t.ok;
  j["unavailable"] = t.unavailable;
  j["alerts"] = t.alerts;
  j["misleading"] = t.misleading;
  j["hazardous"] = t.hazardous;
  j["availability"] = t.availability();
  j["misleading_rate_bound95"] = t.misleading_rate_bound();
  j["integrity_risk"] = p.integrity_risk;
  j["alert_limit_m"] = p.alert_limit_m;
  j["worst_error_over_pl"] = t.worst_error_over_pl;
  return j;
}

std::string integrity_line(const sim::IntegrityTally& t, const positioning::IntegrityParams& p) {
  return fmt::format(
      "integrity: {} estimates, availability {:.2f} % (alert limit {:.2f} m), {} unavailable, {} alerts, {} misleading ({} hazardous; "
      "rate ≤ {:.2e} at 95 %, configured risk {:.0e}), worst error/PL {:.3f}\n",
      t.estimates, 100.0 * t.availability(), p.alert_limit_m, t.unavailable, t.alerts, t.misleading, t.hazardous, t.misleading_rate_bound(),
      p.integrity_risk, t.worst_error_over_pl);
}

void print_table(const sim::MissionResult& m, std::ostream& out) {
  out << fmt::format("scenario {}: {}, policy {}, {} estimation{}\n", m.scenario, m.formation.describe(), m.policy, m.estimation,
                     m.snapshots_per_round > 1 ? fmt::format(", {} measurement snapshots per round", m.snapshots_per_round) : "");
  out << table_header();
  for (const sim::RoundRecord& r : m.rounds) out << table_row(r);
  out << final_line(m.converged, m.rounds_used, m.emissions_total, m.rounds.back().score);
}

}  // namespace swarm::cli
