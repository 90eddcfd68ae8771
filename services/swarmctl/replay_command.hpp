#pragma once
// `swarmctl replay FILE.mcap`: republishes a recording's messages on a domain as the CDR bytes they
// were recorded as, at the recorded pace (scaled by --speed) or as fast as possible, on the topics
// they were recorded from (or the --topics chosen, within --start/--end). Messages go out in the
// order and at the times they were produced (their publish time, see
// swarm/recording/production_order.hpp), not as the recorder happened to receive them. DDS orders
// samples per writer (per topic) only: the pacing keeps a round's measurements ahead of the next
// round's schedule, as in the mission, so --as-fast-as-possible is for tools that do not care about
// cross-topic order. Replaying a mission's schedule, announcements and measurements into a fresh
// swarm-positioning reproduces the recorded estimates. A file without a summary is scanned and
// replayed up to its last complete chunk (a warning says so); a damaged chunk stops the replay (exit 1;
// what came before it is published), and one a scan skipped is named (exit 1).

#include "recording_query.hpp"

#include <iosfwd>
#include <optional>
#include <string>

namespace swarm::cli {

struct ReplayOptions {
  std::string path;
  std::optional<int> domain;
  double speed = 1.0;
  bool as_fast_as_possible = false;
  RecordingRange range;               // empty topics: every recorded topic SilentSwarm knows
  double wait_subscribers_s = 2.0;    // before the first sample: until every writer has a reader, at most this long
  double delay_s = 0.5;               // then this long, so that the readers have matched back
  double reorder_window_s = 5.0;      // how late a received sample may be and still go back to its production time
  std::string profile;
};

// 0 replayed (also a scanned file), 1 a damaged chunk, 2 unreadable file or bad option, 130 interrupted.
int run_replay(const ReplayOptions& options, std::ostream& out, std::ostream& err);

}  // namespace swarm::cli
