#pragma once
// The per-round report both `swarmctl simulate` and `swarmctl run` print: one table row or one JSON
// line per round, same columns and schema, so their outputs compare line by line.

#include "swarm/sim/integrity_tally.hpp"
#include "swarm/sim/mission.hpp"

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>

namespace swarm::cli {

nlohmann::ordered_json round_json(const sim::RoundRecord& r);
std::string table_header();
std::string table_row(const sim::RoundRecord& r);
std::string final_line(bool converged, int rounds, int emissions, const sim::FormationScore& last);
void print_table(const sim::MissionResult& m, std::ostream& out);
// The integrity figures of a tally (its Stanford regions, availability, the misleading rate's bound).
nlohmann::ordered_json integrity_json(const sim::IntegrityTally& t, const positioning::IntegrityParams& p);
std::string integrity_line(const sim::IntegrityTally& t, const positioning::IntegrityParams& p);

}  // namespace swarm::cli
