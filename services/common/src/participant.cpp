#include "swarm/dds/participant.hpp"

#include "swarm/msg/swarmTypeObject.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <cstdlib>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <thread>

namespace swarm::dds {

using namespace eprosima::fastdds::dds;

namespace {
// A name in the profiles (the discovery server's) may resolve only some seconds after a container
// (re)starts; a malformed file is refused after the same wait.
constexpr std::chrono::milliseconds kProfilesPatience{30000};
constexpr std::chrono::milliseconds kProfilesRetry{500};
// The domains make-pki.sh grants (the DDS Security range; Cyclone DDS 0.10 refuses documents past it).
constexpr int kMaxSecureDomain = 230;
}  // namespace

bool load_profiles_file(const std::string& path, std::chrono::milliseconds patience, std::chrono::milliseconds retry) {
  // Loaded once in this process: done. (Fast DDS 2.9.1 keeps a file that failed once marked failed
  // even after a later parse succeeded, and parses it again, host names included, at every call.)
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard lock(mutex);
  if (loaded.count(path)) return true;
  auto* factory = DomainParticipantFactory::get_instance();
  factory->load_profiles();  // once per process: after it, the default QoS follows the profiles
  const auto until = std::chrono::steady_clock::now() + patience;
  for (int attempt = 1;; ++attempt) {
    // Parsed at once if Fast DDS loaded it fine at start-up; a failed file is parsed again.
    if (factory->load_XML_profiles_file(path) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      loaded.insert(path);
      // The factory took its default QoS when it first loaded the profiles: again, from this file.
      factory->set_default_participant_qos(PARTICIPANT_QOS_DEFAULT);
      if (attempt > 1) spdlog::info("event=profiles_loaded file={} attempts={}", path, attempt);
      return true;
    }
    if (std::chrono::steady_clock::now() + retry > until) return false;
    spdlog::warn("event=profiles_retry file={} attempt={} detail=\"Fast DDS could not load it; trying again\"", path, attempt);
    std::this_thread::sleep_for(retry);
  }
}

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

// The DDS Security plugins with this identity's files from make-pki.sh's directory (file:// URIs,
// which Fast DDS wants absolute). A missing file is named before Fast DDS gets to refuse it.
void apply_security(DomainParticipantQos& qos, const std::string& dir, const std::string& identity) {
  namespace fs = std::filesystem;
  auto file = [&](const std::string& name) {
    const fs::path p = fs::absolute(fs::path(dir) / name);
    if (!fs::exists(p))
      throw std::runtime_error(fmt::format("secure mode: {} is missing (make the PKI with deploy/security/make-pki.sh --dir {}; identity '{}')",
                                           p.string(), dir, identity));
    return "file://" + p.string();
  };
  auto& props = qos.properties().properties();
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file("identity_ca.pem"));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(identity + ".pem"));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(identity + ".key"));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file("permissions_ca.pem"));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file("governance.smime"));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(identity + ".smime"));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

std::string security_dir() {
  const char* dir = std::getenv("SWARM_SECURITY_DIR");
  return dir ? dir : "";
}

std::string drone_partition(int drone) { return fmt::format("drone-{}", drone); }

namespace {

// The drones a writer's partitions speak for: the ids of its drone_partition(id) entries.
std::set<int> partition_drones(const std::vector<std::string>& partitions) {
  constexpr std::string_view kPrefix = "drone-";
  std::set<int> ids;
  for (const auto& p : partitions) {
    if (p.rfind(kPrefix, 0) != 0) continue;
    const std::string n = p.substr(kPrefix.size());
    if (n.empty() || n.size() > 9 || n.find_first_not_of("0123456789") != std::string::npos) continue;
    ids.insert(std::stoi(n));
  }
  return ids;
}

}  // namespace

struct Participant::WriterRegistry {
  mutable std::mutex mutex;
  std::map<std::uint64_t, std::set<int>> drones;  // by folded writer GUID: parsed once, at discovery
};

class Participant::PeerListener : public DomainParticipantListener {
 public:
  PeerListener(std::function<void(const PeerEvent&)> f, std::shared_ptr<WriterRegistry> writers) : f_(std::move(f)), writers_(std::move(writers)) {}
  // Secure mode: every remote writer's partitions as its authenticated discovery data says.
  void on_publisher_discovery(DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (!writers_) return;
    using W = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
    InstanceHandle_t handle;
    handle = info.info.guid();
    std::lock_guard lock(writers_->mutex);
    if (info.status == W::REMOVED_WRITER) writers_->drones.erase(fold(handle));
    else writers_->drones[fold(handle)] = partition_drones(info.info.m_qos.m_partition.names());
  }
  // A handshake that fails is only a Fast DDS warning: it goes to the service's log as one.
  void onParticipantAuthentication(DomainParticipant*, eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    std::ostringstream g;
    g << info.guid;
    if (info.status == eprosima::fastrtps::rtps::ParticipantAuthenticationInfo::UNAUTHORIZED_PARTICIPANT)
      spdlog::warn("event=authentication_failed guid={} detail=\"a participant failed the DDS Security handshake (certificate, CA or permissions)\"", g.str());
    else
      spdlog::debug("event=authenticated guid={}", g.str());
  }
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
  std::shared_ptr<WriterRegistry> writers_;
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
  m.reception_timestamp_ns = static_cast<std::int64_t>(info.reception_timestamp.seconds()) * 1000000000LL + info.reception_timestamp.nanosec();
  m.publication_handle = fold(info.publication_handle);
  m.sequence_number = info.sample_identity.sequence_number().to64long();
  return m;
}

void Participant::keep_all_history(DataReaderQos& q) {
  q.history().kind = KEEP_ALL_HISTORY_QOS;
  // Fast DDS insists on max_samples >= max_instances * max_samples_per_instance.
  q.resource_limits().max_samples_per_instance = kRawKeepAllSamples;
  q.resource_limits().max_samples = kMaxInstances * kRawKeepAllSamples;
}

Participant::Participant(const ParticipantOptions& options, std::function<void(const PeerEvent&)> on_peer)
    : domain_(options.domain), type_information_(options.type_information) {
  auto* factory = DomainParticipantFactory::get_instance();
  // Profiles first: get_default_participant_qos() reflects FASTRTPS_DEFAULT_PROFILES_FILE only after this.
  factory->load_profiles();
  if (const char* file = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); file && *file && !load_profiles_file(file, kProfilesPatience, kProfilesRetry))
    throw std::runtime_error(fmt::format("the Fast DDS profiles file {} (FASTRTPS_DEFAULT_PROFILES_FILE) did not load within {} s (Fast DDS's "
                                         "XMLPARSER errors above say why; a host name in it that does not resolve is one cause): not "
                                         "running on Fast DDS's defaults instead",
                                         file, kProfilesPatience.count() / 1000));
  if (options.type_information) registerswarmTypes();
  DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name(options.name);
  if (!options.user_data.empty()) qos.user_data().data_vec(std::vector<eprosima::fastrtps::rtps::octet>(options.user_data.begin(), options.user_data.end()));
  // A process killed and started again takes its predecessor's participant id, so its locators. A
  // Fast DDS 2.9.1 peer that still holds the dead predecessor (its lease not yet expired) does not
  // answer the newcomer's announcement: the newcomer learns of the peer only at the peer's next
  // periodic announcement (with Fast DDS's default period, up to 3 s later). Announcing at least
  // every kAnnouncementPeriod bounds that wait.
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  double announce_s = static_cast<double>(kAnnouncementPeriod.count()) / 1000.0;
  if (options.lease) {
    const double s = static_cast<double>(options.lease->count()) / 1000.0;
    discovery.leaseDuration = eprosima::fastrtps::Duration_t(s);
    announce_s = std::min(announce_s, s / 4.0);
  }
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(announce_s);
  const std::string pki = security_dir();
  std::vector<std::string> partitions;
  if (!pki.empty()) {
    secure_ = true;
    identity_ = options.identity;
    if (options.identity.empty()) throw std::runtime_error("secure mode (SWARM_SECURITY_DIR): this participant has no identity");
    if (domain_ > kMaxSecureDomain)
      throw std::invalid_argument(fmt::format("secure mode: DDS domain {} is outside 0..{}, the domains the governance and permissions "
                                              "documents grant (deploy/security/make-pki.sh)",
                                              domain_, kMaxSecureDomain));
    apply_security(qos, pki, options.identity);
    partitions = options.partitions.empty() ? std::vector<std::string>{options.identity} : options.partitions;
    writers_ = std::make_shared<WriterRegistry>();
  }
  if (on_peer || writers_) peer_listener_ = std::make_unique<PeerListener>(std::move(on_peer), writers_);
  participant_ = factory->create_participant(domain_, qos, peer_listener_.get(), StatusMask::none());
  if (!participant_)
    throw std::runtime_error(secure_ ? fmt::format("cannot create a secure DDS participant '{}' on domain {} (its certificate, key or "
                                                   "permissions in {} were refused: see Fast DDS's message above)",
                                                   options.identity, domain_, pki)
                                     : fmt::format("cannot create a DDS participant on domain {}", domain_));
  PublisherQos pub = PUBLISHER_QOS_DEFAULT;
  SubscriberQos sub = SUBSCRIBER_QOS_DEFAULT;
  if (secure_) {
    // Writers in this participant's own partitions, which only its permissions grant; readers in all.
    for (const auto& p : partitions) pub.partition().push_back(p.c_str());
    sub.partition().push_back("*");
  }
  publisher_ = participant_->create_publisher(pub);
  subscriber_ = participant_->create_subscriber(sub);
  if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create a DDS publisher/subscriber");
}

Participant::~Participant() {
  if (!participant_) return;
  // Readers first, so no listener runs while the rest goes; then everything the participant owns.
  participant_->set_listener(nullptr);
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

bool Participant::speaks_for(std::uint64_t publication_handle, int drone) const {
  if (!secure_) return true;
  std::lock_guard lock(writers_->mutex);
  const auto it = writers_->drones.find(publication_handle);
  return it != writers_->drones.end() && it->second.count(drone) > 0;
}

DataWriterQos Participant::default_writer_qos() const { return publisher_->get_default_datawriter_qos(); }
DataReaderQos Participant::default_reader_qos() const { return subscriber_->get_default_datareader_qos(); }

eprosima::fastdds::dds::Topic* Participant::topic(std::string_view name, TypeSupport type) {
  {
    const std::string type_name = type.get_type_name();
    const bool raw = dynamic_cast<RawType*>(type.get()) != nullptr;
    if (const auto [it, fresh] = raw_types_.emplace(type_name, raw); !fresh && it->second != raw)
      throw std::runtime_error(fmt::format("topic {}: type {} is already carried {} on this participant", name, type_name, raw ? "typed" : "raw"));
  }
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
  if (!w)
    throw std::runtime_error(secure_ ? fmt::format("cannot create a writer of {}: the permissions of '{}' do not allow writing {} in "
                                                   "its partitions (deploy/security/make-pki.sh roles)",
                                                   topic_name, identity_, topic_name)
                                     : fmt::format("cannot create a writer of {}", topic_name));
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
  if (!r)
    throw std::runtime_error(secure_ ? fmt::format("cannot create a reader of {}: the permissions of '{}' do not allow reading {} "
                                                   "(deploy/security/make-pki.sh roles)",
                                                   topic_name, identity_, topic_name)
                                     : fmt::format("cannot create a reader of {}", topic_name));
  reader_listeners_.push_back(std::move(listener));
}

}  // namespace swarm::dds
