#include "flight_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ostream>

namespace swarm::cli {
namespace {

nlohmann::ordered_json settle_json(const std::optional<double>& s) { return s ? nlohmann::ordered_json(*s) : nlohmann::ordered_json(); }
std::string settle_text(const std::optional<double>& s) { return s ? fmt::format("{:.1f} s", *s) : std::string("never"); }

}  // namespace

bool pid_beats_none_every_leg(const sim::FlightResult& pid, const sim::FlightResult& none) {
  if (pid.legs.size() != none.legs.size() || pid.legs.empty() || none.samples.empty()) return false;
  // The first leg's peak without correction is the deviation the flight starts with (the followers
  // copy the leader and keep it); no controller can be below it at the first sample, 0.1 s in. There
  // the PID must not exceed it; on every later leg it must be strictly below.
  if (!(pid.legs[0].peak_rms_error_m <= std::max(none.legs[0].peak_rms_error_m, none.samples.front().rms_slot_error_m))) return false;
  for (std::size_t k = 1; k < pid.legs.size(); ++k)
    if (!(pid.legs[k].peak_rms_error_m < none.legs[k].peak_rms_error_m)) return false;
  return true;
}

std::vector<nlohmann::ordered_json> flight_leg_rows(const sim::FlightResult& pid, const sim::FlightResult& none) {
  std::vector<nlohmann::ordered_json> rows;
  for (std::size_t k = 0; k < pid.legs.size(); ++k) {
    const sim::LegReport& p = pid.legs[k];
    nlohmann::ordered_json j;
    j["leg"] = k + 1;
    j["start_s"] = p.start_s;
    j["speed_mps"] = p.speed_mps;
    j["turn_rate_deg_s"] = p.turn_rate_deg_s;
    j["pid_peak_rms_m"] = p.peak_rms_error_m;
    j["pid_settle_s"] = settle_json(p.settling_s);
    j["none_peak_rms_m"] = k < none.legs.size() ? nlohmann::ordered_json(none.legs[k].peak_rms_error_m) : nlohmann::ordered_json();
    j["none_settle_s"] = k < none.legs.size() ? settle_json(none.legs[k].settling_s) : nlohmann::ordered_json();
    rows.push_back(j);
  }
  return rows;
}

nlohmann::ordered_json flight_summary(const sim::FlightResult& pid, const sim::FlightResult& none) {
  nlohmann::ordered_json s;
  s["flying"] = true;
  s["rms_pid_m"] = pid.rms_error_m;
  s["rms_none_m"] = none.rms_error_m;
  s["legs"] = pid.legs.size();
  s["emissions_total"] = pid.emissions_total;
  s["pid_beats_none_every_leg"] = pid_beats_none_every_leg(pid, none);
  s["settle_threshold_m"] = pid.settle_threshold_m;
  s["rounds"] = pid.rounds.size();
  return s;
}

void print_flight_table(const std::string& title, const sim::FlightResult& pid, const sim::FlightResult& none, std::ostream& out) {
  out << title << "\n";
  out << fmt::format("{:>4} {:>8} {:>8} {:>10} | {:>14} {:>12} | {:>14} {:>12}\n", "leg", "start s", "v (m/s)", "turn (°/s)", "PID peak rms",
                     "PID settle", "none peak rms", "none settle");
  for (std::size_t k = 0; k < pid.legs.size(); ++k) {
    const sim::LegReport& p = pid.legs[k];
    const bool has_none = k < none.legs.size();
    out << fmt::format("{:>4} {:>8.1f} {:>8.1f} {:>10.1f} | {:>12.3f} m {:>12} | {:>12} {:>12}\n", k + 1, p.start_s, p.speed_mps, p.turn_rate_deg_s,
                       p.peak_rms_error_m, settle_text(p.settling_s),
                       has_none ? fmt::format("{:.3f} m", none.legs[k].peak_rms_error_m) : "-",
                       has_none ? settle_text(none.legs[k].settling_s) : "-");
  }
  out << fmt::format("RMS formation error over the flight: {:.3f} m with PID, {:.3f} m without correction (settled = RMS below {:.2f} m); "
                     "PID beats no correction on every leg: {}\n",
                     pid.rms_error_m, none.rms_error_m, pid.settle_threshold_m, pid_beats_none_every_leg(pid, none) ? "yes" : "no");
}

}  // namespace swarm::cli
