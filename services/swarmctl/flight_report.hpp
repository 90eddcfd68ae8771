#pragma once
// How `swarmctl simulate` and `swarmctl run` report a flying mission: one row per leg (peak RMS and
// settling time with PID and without correction), then a summary; as a table or JSON lines.
//
//   {"leg":k,"start_s":..,"speed_mps":..,"turn_rate_deg_s":..,"pid_peak_rms_m":..,"pid_settle_s":..|null,
//    "none_peak_rms_m":..,"none_settle_s":..|null}
//   {"summary":{"flying":true,"rms_pid_m":..,"rms_none_m":..,"legs":..,"emissions_total":..,
//    "pid_beats_none_every_leg":..}}

#include "swarm/sim/flight.hpp"

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>
#include <vector>

namespace swarm::cli {

// PID strictly below no correction in every leg's peak RMS error.
bool pid_beats_none_every_leg(const sim::FlightResult& pid, const sim::FlightResult& none);

std::vector<nlohmann::ordered_json> flight_leg_rows(const sim::FlightResult& pid, const sim::FlightResult& none);
nlohmann::ordered_json flight_summary(const sim::FlightResult& pid, const sim::FlightResult& none);
// The table: a heading line, the legs, the RMS line.
void print_flight_table(const std::string& title, const sim::FlightResult& pid, const sim::FlightResult& none, std::ostream& out);

}  // namespace swarm::cli
