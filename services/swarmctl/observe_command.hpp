#pragma once
// Watching a running mission: `swarmctl status` prints the formation's latest status (it is
// TRANSIENT_LOCAL, so a late observer gets it at once); `swarmctl echo TOPIC` prints a topic's
// samples as JSON lines (or, --from FILE, a recording's); `swarmctl record -o FILE` writes every
// topic's samples to an MCAP recording (recorder.hpp) until Ctrl-C or --duration.

#include "recording_query.hpp"
#include "swarm/recording/compression.hpp"

#include <iosfwd>
#include <optional>
#include <string>

namespace swarm::cli {

struct ObserveOptions {
  std::optional<int> domain;
  bool json = false;
  double wait_s = 5.0;         // status: how long to wait for a status; echo: stop after this long (0 = until Ctrl-C)
  long count = 0;              // echo: stop after this many samples (0 = no limit)
  std::string profile;         // Fast DDS XML; default $FASTRTPS_DEFAULT_PROFILES_FILE, else the loopback profile
};

// 0 a status was printed, 1 none within wait_s.
int run_status(const ObserveOptions& options, std::ostream& out, std::ostream& err);
// 0 at least one sample (or count reached), 1 none, 2 unknown topic.
int run_echo(const std::string& topic, const ObserveOptions& options, std::ostream& out, std::ostream& err);

// echo --from: the recording's messages of `topic` as JSON lines (decoded with the file's own
// schema); 0 at least one, 1 none or one that does not decode, 2 unreadable file or unknown topic.
int run_echo_recording(const std::string& path, const std::string& topic, const RecordingRange& range, long count, std::ostream& out,
                       std::ostream& err);

// record: `output` is the .mcap file; wait_s the duration (0 = until Ctrl-C); `scenario_path`
// (optional) is attached. 0 when anything was recorded, 1 nothing, 2 the file (or the
// scenario) cannot be read or written.
int run_record(const std::string& output, const std::string& scenario_path, recording::Compression compression, const ObserveOptions& options, std::ostream& out,
               std::ostream& err);

}  // namespace swarm::cli
