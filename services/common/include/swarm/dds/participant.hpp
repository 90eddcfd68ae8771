#pragma once
// One DomainParticipant and the writers and readers made from it, deleted in the right order when it
// goes. Profiles from FASTRTPS_DEFAULT_PROFILES_FILE are loaded before the default QoS is read (Fast
// DDS 2.9 silently ignores them otherwise); types are registered without type information unless
// asked for, so DDS implementations other than Fast DDS can match (idl/README.md).

#include "swarm/dds/raw_type.hpp"
#include "swarm/dds/topics.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarm::dds {

struct ParticipantOptions {
  int domain = 0;
  std::string name;                 // shows up in discovery and in tools
  std::string user_data;            // e.g. "swarm-drone ids=1,2,3": who this participant is
  bool type_information = false;    // announce type objects in discovery (Fast DDS tools; breaks Cyclone 0.10)
  // Participant liveliness lease (default: Fast DDS's 20 s). The participant announces itself every
  // quarter lease, and at least every kAnnouncementPeriod (participant.cpp says why).
  std::optional<std::chrono::milliseconds> lease;
  // DDS Security (docs/operations.md "Security"), on when SWARM_SECURITY_DIR (--security-dir) names a PKI made by
  // deploy/security/make-pki.sh: the identity this participant authenticates as (drone-3, drone-0-9,
  // positioning, formation, observer, recorder), whose certificate, key and permissions are there.
  std::string identity;
  // Secure mode: the partitions this participant's writers publish in, which its permissions name
  // (a drone process: drone-<id> for each of its drones; empty: the identity). Readers read every
  // partition ("*"). A sample is bound to its writer's authenticated partitions (speaks_for).
  std::vector<std::string> partitions;
};

// The PKI directory of secure mode: $SWARM_SECURITY_DIR, empty when plain.
std::string security_dir();
// A drone's own partition in secure mode, "drone-<id>": what its permissions grant (make-pki.sh).
std::string drone_partition(int drone);

// Which other participant joined or left, with its user data.
struct PeerEvent {
  enum Kind { joined, left } kind = joined;
  std::string name;
  std::string user_data;
  std::string guid;
};

// Loads the Fast DDS profiles file `path` (FASTRTPS_DEFAULT_PROFILES_FILE), trying again every
// `retry` until `patience` has passed, and makes its default participant profile the one new
// participants get. False if it never loaded. Fast DDS on its own logs a parse error and goes on with
// its built-in defaults (simple discovery): a container restarted while its network's DNS has no
// answer for `discovery-server` yet would run isolated from every discovery-server client.
bool load_profiles_file(const std::string& path, std::chrono::milliseconds patience, std::chrono::milliseconds retry);

// The domain to use: --domain if given, else SWARM_DOMAIN_ID, else 0. Fails on a value outside 0..232.
int resolve_domain(std::optional<int> flag);

class Participant {
 public:
  explicit Participant(const ParticipantOptions& options, std::function<void(const PeerEvent&)> on_peer = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  template <class Msg>
  class Writer {
   public:
    bool write(const Msg& sample) { return writer_->write(const_cast<Msg*>(&sample)); }
    [[nodiscard]] int matched() const;
    // Blocks until every matched reliable reader acknowledged what was written (or the timeout):
    // before a service exits, so its last samples are not lost with its participant.
    bool wait_acknowledged(std::chrono::milliseconds timeout) {
      return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<double>(timeout.count()) / 1000.0)) ==
             eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
    }
    eprosima::fastdds::dds::DataWriter* raw() { return writer_; }
   private:
    friend class Participant;
    explicit Writer(eprosima::fastdds::dds::DataWriter* w) : writer_(w) {}
    eprosima::fastdds::dds::DataWriter* writer_;
  };

  struct SampleMeta {
    std::int64_t source_timestamp_ns = 0;     // when the writer wrote it (its clock)
    std::int64_t reception_timestamp_ns = 0;  // when it reached this reader
    std::uint64_t publication_handle = 0;     // which writer (stable per remote writer)
    std::uint64_t sequence_number = 0;        // the writer's: consecutive, so a gap is a sample this reader never got
  };
  // Called on a Fast DDS thread for every valid sample taken.
  template <class Msg>
  using Handler = std::function<void(const Msg&, const SampleMeta&)>;
  // Called when a matched writer's liveliness lapses (alive = false) or returns.
  using LivelinessHandler = std::function<void(std::uint64_t publication_handle, bool alive)>;

  template <class T>
  Writer<typename T::Type> writer(const T& topic) {
    return Writer<typename T::Type>(create_writer(topic.name, writer_qos(topic, default_writer_qos()), make_type<T>()));
  }

  // A content filter (DDS-SQL on the IDL field names, e.g. "drone = %0") lets the writers drop what
  // this reader does not want before it is sent.
  struct Filter {
    std::string expression;
    std::vector<std::string> parameters;
  };

  template <class T>
  void reader(const T& topic, Handler<typename T::Type> on_sample, LivelinessHandler on_liveliness = {}, const Filter& filter = {}) {
    create_reader(topic.name, reader_qos(topic, default_reader_qos()), make_type<T>(), take_all(std::move(on_sample)), std::move(on_liveliness), filter);
  }

  // A topic's samples as their CDR bytes (raw_type.hpp): for the recorder, replay and echo, which
  // carry samples without looking into them. `keep_all`: the reader keeps every sample until it is
  // taken (up to kRawKeepAllSamples per instance), instead of the topic's history depth, so a busy recorder
  // falls behind rather than losing samples. A participant carries a type either raw or typed, never
  // both (they would share one registration).
  template <class T>
  void raw_reader(const T& topic, Handler<RawSample> on_sample, bool keep_all = false) {
    auto qos = reader_qos(topic, default_reader_qos());
    if (keep_all) keep_all_history(qos);
    create_reader(topic.name, qos, make_raw_type<T>(), take_all(std::move(on_sample)), {}, {});
  }
  template <class T>
  Writer<RawSample> raw_writer(const T& topic) {
    return Writer<RawSample>(create_writer(topic.name, writer_qos(topic, default_writer_qos()), make_raw_type<T>()));
  }
  static constexpr int kRawKeepAllSamples = 256;

  eprosima::fastdds::dds::DomainParticipant* raw() { return participant_; }
  [[nodiscard]] bool secure() const { return secure_; }
  // Whether a sample of this writer may speak for `drone`: in secure mode only if the writer's
  // partitions, as its authenticated discovery announced them, name drone_partition(drone) (which
  // only that drone's permissions grant); plain, always. Thread-safe; no copy per sample.
  [[nodiscard]] bool speaks_for(std::uint64_t publication_handle, int drone) const;
  [[nodiscard]] int domain() const { return domain_; }

 private:
  template <class T>
  eprosima::fastdds::dds::TypeSupport make_type() const {
    return eprosima::fastdds::dds::TypeSupport(new typename T::TypeSupport());
  }
  template <class T>
  eprosima::fastdds::dds::TypeSupport make_raw_type() const {
    return eprosima::fastdds::dds::TypeSupport(new RawType(std::make_unique<typename T::TypeSupport>()));
  }
  static void keep_all_history(eprosima::fastdds::dds::DataReaderQos& qos);
  // What a reader does on data available: takes every sample, hands on the valid ones.
  template <class Sample>
  static std::function<void(eprosima::fastdds::dds::DataReader*)> take_all(Handler<Sample> on_sample) {
    return [on_sample = std::move(on_sample)](eprosima::fastdds::dds::DataReader* r) {
      Sample sample;
      eprosima::fastdds::dds::SampleInfo info;
      while (r->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        on_sample(sample, meta(info));
      }
    };
  }
  static SampleMeta meta(const eprosima::fastdds::dds::SampleInfo& info);
  eprosima::fastdds::dds::DataWriterQos default_writer_qos() const;
  eprosima::fastdds::dds::DataReaderQos default_reader_qos() const;
  eprosima::fastdds::dds::Topic* topic(std::string_view name, eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriter* create_writer(std::string_view topic, const eprosima::fastdds::dds::DataWriterQos& qos,
                                                    eprosima::fastdds::dds::TypeSupport type);
  void create_reader(std::string_view topic, const eprosima::fastdds::dds::DataReaderQos& qos, eprosima::fastdds::dds::TypeSupport type,
                     std::function<void(eprosima::fastdds::dds::DataReader*)> take, LivelinessHandler on_liveliness, const Filter& filter);

  class PeerListener;
  class ReaderListener;

  struct WriterRegistry;  // remote writers' partitions (secure mode)

  int domain_;
  bool type_information_;
  bool secure_ = false;
  std::string identity_;  // secure mode: make-pki.sh's name for this participant
  std::shared_ptr<WriterRegistry> writers_;
  std::unique_ptr<PeerListener> peer_listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
  std::map<std::string, bool, std::less<>> raw_types_;  // by type name: registered as RawType
  std::vector<std::unique_ptr<ReaderListener>> reader_listeners_;
};

template <class Msg>
int Participant::Writer<Msg>::matched() const {
  eprosima::fastdds::dds::PublicationMatchedStatus s;
  writer_->get_publication_matched_status(s);
  return s.current_count;
}

}  // namespace swarm::dds
