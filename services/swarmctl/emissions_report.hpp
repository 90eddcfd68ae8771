#pragma once
// `swarmctl emissions FILE.mcap`: who broke electromagnetic silence in a recorded mission, and when:
// from the recorded swarm/emitter_schedule (who was to emit, who took part) and
// swarm/emitter_announcement (who did: one announcement per signal sent), per drone its emissions
// and the rounds it emitted in, and for the swarm the share of drone-rounds that stayed silent.
// Anonymous emitters (announcing emitter -1) are counted apart. Reads the file only; no DDS.

#include "recording_query.hpp"

#include <iosfwd>
#include <string>

namespace swarm::cli {

struct EmissionsReportOptions {
  std::string path;
  RecordingRange range;  // --start/--end (the topics are the two above)
  bool json = false;
};

// 0 reported, 1 no schedule in the range (or a damaged chunk), 2 not a readable recording.
int run_emissions_report(const EmissionsReportOptions& options, std::ostream& out, std::ostream& err);

}  // namespace swarm::cli
