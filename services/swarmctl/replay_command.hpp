#pragma once
// `swarmctl replay FILE.swarmrec`: republishes a recording on a domain, at its recorded pace (scaled
// by --speed) or as fast as possible, on the topics it was recorded from (or the --topics chosen).
// Samples go out in the order and at the times they were produced (their stamp_ns, see
// swarm/recording/production_order.hpp), not as the recorder happened to receive them: a sample the
// recorder got late is put back where it belongs. DDS orders samples per writer (per topic) only: the
// pacing keeps a round's measurements ahead of the next round's schedule, as in the mission, so
// --as-fast-as-possible is for tools that do not care about cross-topic order. Replaying a mission's
// schedule, announcements and measurements into a fresh swarm-positioning reproduces the recorded
// estimates. A cut-off file is replayed up to its last whole record (a
// warning names the byte); a corrupt record stops the replay with its byte offset (exit 1).

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace swarm::cli {

struct ReplayOptions {
  std::string path;
  std::optional<int> domain;
  double speed = 1.0;
  bool as_fast_as_possible = false;
  std::vector<std::string> topics;    // empty: every recorded topic
  double wait_subscribers_s = 2.0;    // before the first sample: until every writer has a reader, at most this long
  double delay_s = 0.5;               // then this long, so that the readers have matched back
  double reorder_window_s = 5.0;      // how late a received sample may be and still go back to its production time
  std::string profile;
};

// 0 replayed (also a cut-off file), 1 corrupt record, 2 unreadable file or bad option.
int run_replay(const ReplayOptions& options, std::ostream& out, std::ostream& err);

}  // namespace swarm::cli
