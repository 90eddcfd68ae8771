// --topics, --start and --end: what a command reads of a recording; --compression: how one is
// written (recording_query.hpp).
#include "command.hpp"
#include "recording_query.hpp"

#include <map>
#include <string>

namespace swarm::cli {

void add_range_options(CLI::App& cmd, RecordingRange& range) {
  cmd.add_option("--topics", range.topics, "Only these topics (comma separated; default: all)")->delimiter(',');
  cmd.add_option("--start", range.start_s, "From this many seconds after the recording's first message")->check(finite_range(0.0, 1e9));
  cmd.add_option("--end", range.end_s, "Up to this many seconds after the recording's first message")->check(finite_range(0.0, 1e9));
}

void add_compression_option(CLI::App& cmd, recording::Compression& compression) {
  static const std::map<std::string, recording::Compression> names{
      {"zstd", recording::Compression::zstd}, {"lz4", recording::Compression::lz4}, {"none", recording::Compression::none}};
  cmd.add_option("--compression", compression, "How the recording's chunks are compressed: zstd (default), lz4 or none")
      ->transform(CLI::CheckedTransformer(names, CLI::ignore_case))
      ->option_text("zstd|lz4|none");
}

}  // namespace swarm::cli
