#pragma once
// What a command reads of a recording: --topics, and --start/--end in seconds from the recording's
// first message (as `mcap cat` and `ros2 bag play --start-offset` count). Checked against the file:
// an unknown topic is an error naming the ones it holds.

#include "swarm/recording/compression.hpp"
#include "swarm/recording/mcap_reader.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarm::cli {

struct RecordingRange {
  std::vector<std::string> topics;
  std::optional<double> start_s;
  std::optional<double> end_s;
};

// Adds --topics, --start and --end to a command (commands/recording_range.cpp: the executable's).
void add_range_options(CLI::App& cmd, RecordingRange& range);
// Adds --compression zstd|lz4|none (a recording's chunks; zstd by default) to a command.
void add_compression_option(CLI::App& cmd, recording::Compression& compression);

// The query for `reader`; throws std::invalid_argument naming an unknown topic or an empty range.
recording::Query make_query(const recording::McapReader& reader, const RecordingRange& range);

// A recording opened for a command: the reader and the query for `range`. Throws what McapReader
// and make_query throw.
struct OpenRecording {
  std::unique_ptr<recording::McapReader> reader;
  recording::Query query;
};
OpenRecording open_recording(const std::string& path, const RecordingRange& range);

// The topics of a recording, comma separated.
std::string recorded_topics(const recording::McapReader& reader);

}  // namespace swarm::cli
