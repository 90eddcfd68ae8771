#pragma once
// `swarmctl info FILE.mcap`: what a recording holds (from its summary: topics and their types,
// messages per topic, the time it spans, chunks and compression, the recorder, the attachments),
// or with --samples every message as a JSON line {"log_time", "publish_time", "topic", "sequence",
// "sample"} for jq and scripts (decoded with the schema in the file). A file without a summary (its
// recorder was killed) is scanned instead, and said so; --salvage rewrites it with one. Reads the
// file only; no DDS.

#include "recording_query.hpp"

#include <iosfwd>
#include <string>

namespace swarm::cli {

struct InfoOptions {
  std::string path;
  bool samples = false;
  bool json = false;
  bool salvage = false;
  RecordingRange range;
};

// 0 read (a scanned file with only a cut tail too, with a warning), 1 damaged chunks skipped or a
// sample that does not decode, 2 not a readable MCAP file or a bad option.
int run_info(const InfoOptions& options, std::ostream& out, std::ostream& err);

}  // namespace swarm::cli
