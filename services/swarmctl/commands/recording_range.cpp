// --topics, --start and --end: what a command reads of a recording (recording_query.hpp).
#include "command.hpp"
#include "recording_query.hpp"

namespace swarm::cli {

void add_range_options(CLI::App& cmd, RecordingRange& range) {
  cmd.add_option("--topics", range.topics, "Only these topics (comma separated; default: all)")->delimiter(',');
  cmd.add_option("--start", range.start_s, "From this many seconds after the recording's first message")->check(finite_range(0.0, 1e9));
  cmd.add_option("--end", range.end_s, "Up to this many seconds after the recording's first message")->check(finite_range(0.0, 1e9));
}

}  // namespace swarm::cli
