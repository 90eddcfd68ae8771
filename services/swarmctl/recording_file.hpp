#pragma once
// A SilentSwarm recording being written: an MCAP file (librecording) with a Metadata record (the
// recorder, the domain, the build), the scenario as an attachment, and one channel per topic of
// topics.hpp (recorded_topics.hpp: one omgidl schema per type, swarm.idl's text; CDR messages). The
// recorder writes the bytes it took off the bus; tests and tools write typed samples.

#include "recorded_topics.hpp"
#include "swarm/recording/mcap_writer.hpp"

#include <chrono>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace swarm::cli {

// The wall clock, ns since the Unix epoch: a recording's times.
inline std::uint64_t now_unix_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

struct RecordingInfo {
  int domain = 0;
  std::string recorder;       // e.g. "swarmctl record"
  std::string scenario_path;  // attached when given; throws std::runtime_error when unreadable
};

class RecordingFile {
 public:
  RecordingFile(const std::string& path, const RecordingInfo& info, recording::WriterOptions options = {});

  // The channel a topic is recorded on.
  template <class T>
  [[nodiscard]] std::uint16_t channel(const T& topic) const {
    return channels_.at(std::string(topic.name));
  }
  // One message: `cdr` as on the wire (its encapsulation header included), the recorder's log time
  // and the writer's source timestamp, ns since the Unix epoch.
  void write(std::uint16_t channel, std::span<const std::uint8_t> cdr, std::uint64_t log_ns, std::uint64_t publish_ns);
  // A typed sample, serialised by its generated type support (as a Fast DDS writer would).
  template <class T>
  void write(const T& topic, const typename T::Type& sample, std::uint64_t log_ns, std::uint64_t publish_ns) {
    write(channel(topic), dds::encode_cdr(topic, sample), log_ns, publish_ns);
  }
  // The channel of each topic.
  [[nodiscard]] const std::map<std::string, std::uint16_t>& channels() const { return channels_; }

  [[nodiscard]] recording::McapWriter& writer() { return writer_; }
  [[nodiscard]] const recording::McapWriter& writer() const { return writer_; }

 private:
  recording::McapWriter writer_;
  std::map<std::string, std::uint16_t> channels_;  // by topic
  std::vector<std::uint32_t> sequence_;            // by channel id: messages so far
};

}  // namespace swarm::cli
