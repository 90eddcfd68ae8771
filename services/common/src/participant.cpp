#include "swarm/dds/participant.hpp"

#include "swarm/msg/swarmTypeObject.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <stdexcept>

namespace swarm::dds {

using namespace eprosima::fastdds::dds;

int resolve_domain(std::optional<int> flag) {
  int domain = 0;
  if (flag) {
    domain = *flag;
  } else if (const char* env = std::getenv("SWARM_DOMAIN_ID"); env && *env) {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (*end != '\0') throw std::invalid_argument(fmt::format("SWARM_DOMAIN_ID={} is not a number", env));
    domain = static_cast<int>(v);
  }
  if (domain < 0 || domain > 232) throw std::invalid_argument(fmt::format("DDS domain {} is outside 0..232", domain));
  return domain;
}

namespace {

// A writer's 16-byte handle (its GUID) folded to 64 bits (FNV-1a): enough to tell writers apart.
std::uint64_t fold(const InstanceHandle_t& h) {
  std::uint64_t x = 1469598103934665603ULL;
  for (std::size_t i = 0; i < 16; ++i) x = (x ^ h.value[i]) * 1099511628211ULL;
  return x;
}

}  // namespace

class Participant::PeerListener : public DomainParticipantListener {
 public:
  explicit PeerListener(std::function<void(const PeerEvent&)> f) : f_(std::move(f)) {}
  void on_participant_discovery(DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    if (!f_) return;
    PeerEvent e;
    if (info.status == S::DISCOVERED_PARTICIPANT) e.kind = PeerEvent::joined;
    else if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) e.kind = PeerEvent::left;
    else return;
    e.name = info.info.m_participantName.to_string();
    const auto& d = info.info.m_userData.data_vec();
    e.user_data.assign(d.begin(), d.end());
    std::ostringstream g;
    g << info.info.m_guid;
    e.guid = g.str();
    f_(e);
  }

 private:
  std::function<void(const PeerEvent&)> f_;
};

class Participant::ReaderListener : public DataReaderListener {
 public:
  ReaderListener(std::function<void(DataReader*)> take, LivelinessHandler liveliness)
      : take_(std::move(take)), liveliness_(std::move(liveliness)) {}
  void on_data_available(DataReader* reader) override { take_(reader); }
  void on_liveliness_changed(DataReader*, const LivelinessChangedStatus& status) override {
    if (!liveliness_) return;
    const std::uint64_t handle = fold(status.last_publication_handle);
    if (status.not_alive_count_change > 0) liveliness_(handle, false);
    if (status.alive_count_change > 0) liveliness_(handle, true);
  }

 private:
  std::function<void(DataReader*)> take_;
  LivelinessHandler liveliness_;
};

Participant::SampleMeta Participant::meta(const SampleInfo& info) {
  SampleMeta m;
  m.source_timestamp_ns = static_cast<std::int64_t>(info.source_timestamp.seconds()) * 1000000000LL + info.source_timestamp.nanosec();
  m.publication_handle = fold(info.publication_handle);
  return m;
}

Participant::Participant(const ParticipantOptions& options, std::function<void(const PeerEvent&)> on_peer)
    : domain_(options.domain), type_information_(options.type_information) {
  auto* factory = DomainParticipantFactory::get_instance();
  // Profiles first: get_default_participant_qos() reflects FASTRTPS_DEFAULT_PROFILES_FILE only after this.
  factory->load_profiles();
  if (options.type_information) registerswarmTypes();
  DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(options.name);
  if (!options.user_data.empty()) qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(options.user_data.begin(), options.user_data.end()));
  // A process killed and started again takes its predecessor's participant id, so its locators. A
  // Fast DDS 2.9.1 peer that still holds the dead predecessor (its lease not yet expired) does not
  // answer the newcomer's announcement: the newcomer learns of the peer only at the peer's next
  // periodic announcement (measured: a restarted drone waited 2.9 s for the formation, with Fast
  // DDS's default period of 3 s). Announcing at least every kAnnouncementPeriod bounds that wait.
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  double announce_s = static_cast<double>(kAnnouncementPeriod.count()) / 1000.0;
  if (options.lease) {
    const double s = static_cast<double>(options.lease->count()) / 1000.0;
    discovery.leaseDuration = eprosima::fastrtps::Duration_t(s);
    announce_s = std::min(announce_s, s / 4.0);
  }
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(announce_s);
  if (on_peer) peer_listener_ = std::make_unique<PeerListener>(std::move(on_peer));
  participant_ = factory->create_participant(domain_, qos, peer_listener_.get(), StatusMask::none());
  if (!participant_) throw std::runtime_error(fmt::format("cannot create a DDS participant on domain {}", domain_));
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create a DDS publisher/subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  // Readers first, so no listener runs while the rest goes; then everything the participant owns.
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

DataWriterQos Participant::default_writer_qos() const { return publisher_->get_default_datawriter_qos(); }
DataReaderQos Participant::default_reader_qos() const { return subscriber_->get_default_datareader_qos(); }

eprosima::fastdds::dds::Topic* Participant::topic(std::string_view name, TypeSupport type) {
  if (const auto it = topics_.find(name); it != topics_.end()) return it->second;
  if (!type_information_) {
    type->auto_fill_type_information(false);
    type->auto_fill_type_object(false);
  }
  const std::string type_name = type.get_type_name();
  if (!participant_->find_type(type_name).empty()) {
    // already registered by an earlier topic of the same type
  } else if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error(fmt::format("cannot register DDS type {}", type_name));
  }
  eprosima::fastdds::dds::Topic* t = participant_->create_topic(std::string(name), type_name, TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error(fmt::format("cannot create DDS topic {}", name));
  topics_.emplace(std::string(name), t);
  return t;
}

DataWriter* Participant::create_writer(std::string_view topic_name, const DataWriterQos& qos, TypeSupport type) {
  DataWriter* w = publisher_->create_datawriter(topic(topic_name, std::move(type)), qos);
  if (!w) throw std::runtime_error(fmt::format("cannot create a writer of {}", topic_name));
  return w;
}

void Participant::create_reader(std::string_view topic_name, const DataReaderQos& qos, TypeSupport type,
                                std::function<void(DataReader*)> take, LivelinessHandler on_liveliness, const Filter& filter) {
  auto listener = std::make_unique<ReaderListener>(std::move(take), std::move(on_liveliness));
  StatusMask mask = StatusMask::data_available() << StatusMask::liveliness_changed();
  TopicDescription* description = topic(topic_name, std::move(type));
  if (!filter.expression.empty()) {
    // The SQL filter reads the type's description from the local type-object registry; registering
    // is local (what discovery announces is set per type in topic()) and idempotent.
    registerswarmTypes();
    const std::string name = fmt::format("{}/filtered{}", topic_name, reader_listeners_.size());
    description = participant_->create_contentfilteredtopic(name, static_cast<eprosima::fastdds::dds::Topic*>(description), filter.expression,
                                                            filter.parameters);
    if (!description) throw std::runtime_error(fmt::format("cannot filter {} by '{}'", topic_name, filter.expression));
  }
  DataReader* r = subscriber_->create_datareader(description, qos, listener.get(), mask);
  if (!r) throw std::runtime_error(fmt::format("cannot create a reader of {}", topic_name));
  reader_listeners_.push_back(std::move(listener));
}

}  // namespace swarm::dds
