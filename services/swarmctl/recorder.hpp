#pragma once
// Records a mission to an MCAP file (librecording; docs/recordings.md): a participant of its own
// subscribes to every topic (topics.hpp: the swarm/ topics, and sim/, the simulator's truth, for
// scoring and plots afterwards) and takes each sample as its CDR bytes, untouched: one channel per
// topic, one omgidl schema per type (swarm.idl's text), log time = receive time, publish time = the
// writer's source timestamp. A Metadata record names the recorder, the domain and the build; the
// scenario file is an attachment.
//
// Samples arrive on Fast DDS threads; appends are serialised here. A chunk is written once it holds
// a megabyte, or has been open for `chunk_age`, so a recorder killed with -9 loses at most that
// much. The readers keep every sample until it is taken (keep_all), and every writer's sequence
// numbers are followed: one missing from the range that arrived is a sample this recorder lost,
// counted in dropped() (a recorder started mid-mission also counts what its writers' histories no
// longer held between instances). A failed write (disk full) is counted and logged once, its
// chunk's samples counted as dropped, never fatal to the mission.

#include "swarm/dds/participant.hpp"
#include "recording_file.hpp"

#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

namespace swarm::cli {

struct RecorderOptions {
  std::string path;
  std::string recorder_name;      // e.g. "swarmctl record"
  std::string scenario_path;      // attached when given (for `swarmctl plot`)
  recording::Compression compression = recording::Compression::zstd;
  std::size_t chunk_bytes = 1u << 20;
  std::chrono::milliseconds chunk_age{1000};
};

class Recorder {
 public:
  // Creates the file (throws std::runtime_error naming it, or the scenario, when it cannot), joins
  // the domain of `participant` and subscribes.
  Recorder(const dds::ParticipantOptions& participant, const RecorderOptions& options);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Leaves the domain, writes the last chunk and the summary. Idempotent; the destructor calls it.
  void close();

  [[nodiscard]] long records() const;
  [[nodiscard]] long failed_writes() const;
  // Samples a writer wrote that never reached the recorder (missing from the range of its sequence
  // numbers that arrived), and samples of chunks a failed write lost.
  [[nodiscard]] long dropped() const;
  [[nodiscard]] std::map<std::string, long> per_topic() const;
  [[nodiscard]] const std::string& path() const { return options_.path; }

 private:
  template <class T>
  void subscribe(const T& topic);
  void append(std::uint16_t channel, const dds::RawSample& sample, const dds::Participant::SampleMeta& meta);
  void flush_old_chunks();

  RecorderOptions options_;
  mutable std::mutex mutex_;
  RecordingFile file_;
  std::vector<long> per_channel_;  // samples written, by channel id
  struct Taken {  // of one writer: the sequence numbers taken
    std::uint64_t first = 0, last = 0, count = 0;
  };
  std::unordered_map<std::uint64_t, Taken> writers_;  // by writer (its folded GUID)
  long failed_ = 0;
  std::chrono::steady_clock::time_point chunk_opened_;
  std::condition_variable wake_;
  bool stopping_ = false;  // close() has begun: the flusher ends, then the participant, then the file
  std::thread flusher_;
  std::unique_ptr<dds::Participant> participant_;  // last member: gone before the rest
};

// The recorder's participant: identity "recorder" (secure mode: its permissions read swarm/* and
// sim/*) and a short lease, so that writers stop waiting for a dead recorder's acknowledgements quickly.
dds::ParticipantOptions recorder_participant(int domain, const std::string& name);

// "recorded 812 samples to FILE (0 dropped): swarm/formation_status 3, ...": for summaries.
std::string recording_report(const Recorder& recorder);

// "swarm/formation_status 3, swarm/position_estimates 9": for summaries.
std::string topic_counts(const std::map<std::string, long>& per_topic);

}  // namespace swarm::cli
