#pragma once
// `swarmctl plot FILE.mcap -o FILE.svg [--scenario S] [--start S] [--end S]`: the picture of a recorded mission (see
// plot_svg.hpp), scored against the recorded simulated truth. `swarmctl simulate --plot` draws the
// same picture of an offline run.

#include "recording_query.hpp"

#include <iosfwd>
#include <string>

namespace swarm::cli {

struct PlotOptions {
  std::string input;     // an MCAP recording
  std::string output;    // the SVG to write
  std::string scenario;  // overrides the scenario stored in the recording
  RecordingRange range;  // --start/--end: the rounds whose statuses fall within
};

// 0 written (also from a cut-off recording, with a warning), 1 corrupt recording (byte offset
// named), 2 not a usable recording, or the SVG cannot be written.
int run_plot(const PlotOptions& options, std::ostream& out, std::ostream& err);

}  // namespace swarm::cli
