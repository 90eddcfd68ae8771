#pragma once
// Records a mission: subscribes to every channel (channels.hpp: the swarm/ topics, and sim/, the simulator's truth,
// for scoring and plots afterwards) on a participant and appends each sample to a .swarmrec file
// with its receive time. Samples arrive on Fast DDS threads; appends are serialised here. A failed
// write (disk full) is counted and logged once, never fatal to the mission.

#include "swarm/dds/participant.hpp"
#include "swarm/recording/recording_file.hpp"

#include <chrono>
#include <map>
#include <mutex>
#include <string>

namespace swarm::cli {

class Recorder {
 public:
  // Creates the file (throws std::runtime_error naming it when it cannot) and subscribes. With a
  // scenario file, its text goes into the header (for `swarmctl plot`).
  Recorder(dds::Participant& participant, const std::string& path, int domain, const std::string& recorder_name,
           const std::string& scenario_path = "");

  [[nodiscard]] long records() const;
  [[nodiscard]] long failed_writes() const;
  [[nodiscard]] std::map<std::string, long> per_topic() const;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  template <class T>
  void subscribe(dds::Participant& participant, const T& channel);  // a Channel (channels.hpp)

  using Clock = std::chrono::steady_clock;
  std::string path_;
  Clock::time_point start_;
  mutable std::mutex mutex_;
  recording::RecordingWriter writer_;
  std::map<std::string, long> per_topic_;
  long failed_ = 0;
};

// "swarm/formation_status 3, swarm/position_estimates 9": for summaries.
std::string topic_counts(const std::map<std::string, long>& per_topic);

}  // namespace swarm::cli
