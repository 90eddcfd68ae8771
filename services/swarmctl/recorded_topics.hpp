#pragma once
// SilentSwarm's topics in a recording: each DDS topic (topics.hpp) is an MCAP channel of the same
// name, message encoding "cdr", whose schema is its type in swarm.idl (encoding "omgidl", name the
// IDL's qualified type name); its metadata names the type, the QoS and the domain. Typed views of
// recorded messages (plot, emissions, tests) decode the CDR with the generated type support.

#include "swarm/dds/raw_type.hpp"
#include "swarm/dds/topics.hpp"
#include "swarm/recording/mcap_reader.hpp"

#include <optional>
#include <string>

namespace swarm::cli {

// The channel metadata of a topic: dds.type, dds.domain and its QoS (reliability, durability,
// history, liveliness lease).
template <class T>
recording::mcap::StringMap channel_metadata(const T& topic, int domain) {
  recording::mcap::StringMap m{{"dds.type", dds::type_name(topic)},
                               {"dds.domain", std::to_string(domain)},
                               {"dds.reliability", "reliable"},
                               {"dds.durability", topic.transient_local ? "transient_local" : "volatile"},
                               {"dds.history", "keep_last " + std::to_string(topic.depth)}};
  if (topic.liveliness) m["dds.liveliness_lease_ms"] = std::to_string(dds::kLivelinessLease.count());
  return m;
}

// A recorded message of `topic` as its sample; nullopt when the message is another topic's or
// does not decode.
template <class T>
std::optional<typename T::Type> decode(const T& topic, const recording::Message& m) {
  if (m.channel->topic != topic.name) return std::nullopt;
  typename T::TypeSupport support;
  typename T::Type sample;
  if (!dds::decode_cdr(support, m.data.data(), m.data.size(), &sample)) return std::nullopt;
  return sample;
}

// The recording's start, ns since the Unix epoch: its first message's log time (0 if none).
inline std::uint64_t recording_start_ns(const recording::McapReader& r) { return r.statistics().message_start_time; }

}  // namespace swarm::cli
