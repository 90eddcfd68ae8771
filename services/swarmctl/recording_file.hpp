#pragma once
// A SilentSwarm recording being written: an MCAP file (librecording) with a Metadata record (the
// recorder, the domain, the build), the scenario as an attachment, and one channel per topic of
// topics.hpp (recorded_topics.hpp: one omgidl schema per type, swarm.idl's text; CDR messages). The
// recorder writes the bytes it took off the bus; tests and tools write typed samples.

#include "recorded_topics.hpp"
#include "swarm/recording/mcap_writer.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace swarm::cli {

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
    typename T::TypeSupport support;
    auto* data = const_cast<typename T::Type*>(&sample);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(data)());
    support.serialize(data, &payload);
    write(channel(topic), std::span<const std::uint8_t>(payload.data, payload.length), log_ns, publish_ns);
  }

  [[nodiscard]] recording::McapWriter& writer() { return writer_; }
  [[nodiscard]] const recording::McapWriter& writer() const { return writer_; }

 private:
  recording::McapWriter writer_;
  std::map<std::string, std::uint16_t> channels_;  // by topic
  std::vector<std::uint32_t> sequence_;            // by channel id: messages so far
};

}  // namespace swarm::cli
