#pragma once
// Test support for recorded missions: a recording by topic, the listeners' measurements per round,
// how many of them positioning used per round (its round log), and a reader collecting the
// estimates a positioning service publishes.

#include "swarm/dds/participant.hpp"
#include "swarm/recording/recording_file.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace swarm::test {

// Every sample of a recording, by topic; with `expect_whole`, a cut tail is a test failure.
inline std::map<std::string, std::vector<recording::Record>> read_recording(const std::string& path, bool expect_whole = true) {
  recording::RecordingReader reader(path);
  EXPECT_FALSE(reader.error()) << *reader.error();
  std::map<std::string, std::vector<recording::Record>> by_topic;
  recording::Record r;
  while (reader.next(r)) by_topic[r.topic()].push_back(r);
  EXPECT_FALSE(reader.error()) << reader.summary();
  if (expect_whole) {
    EXPECT_FALSE(reader.truncated()) << reader.summary();
  }
  return by_topic;
}

// The entries of recorded swarm/position_estimates samples by (round, drone); a later sample's entry
// wins (the muster's answers are cumulative: the last names every drone heard).
inline std::map<std::pair<int, int>, recording::PositionEstimate> recorded_estimates(const std::vector<recording::Record>& samples) {
  std::map<std::pair<int, int>, recording::PositionEstimate> out;
  for (const auto& r : samples)
    for (const auto& e : r.position_estimates().estimates()) out[{static_cast<int>(e.round()), e.drone()}] = e;
  return out;
}

// Listeners' measurements per round (not the musters of round 0).
inline std::map<int, long> measurements_per_round(const std::vector<recording::Record>& measurements) {
  std::map<int, long> out;
  for (const auto& r : measurements)
    if (r.bearing_measurement().round() > 0) ++out[static_cast<int>(r.bearing_measurement().round())];
  return out;
}

// Measurements swarm-positioning estimated each round from ("event=round round=R measurements=N").
inline std::map<int, long> measurements_used_per_round(const std::string& positioning_log) {
  std::map<int, long> used;
  std::stringstream log(positioning_log);
  for (std::string line; std::getline(log, line);) {
    const auto at = line.find("event=round round=");
    const auto m = line.find(" measurements=");
    if (at != std::string::npos && m != std::string::npos) used[std::stoi(line.substr(at + 18))] = std::stol(line.substr(m + 14));
  }
  return used;
}

// The estimates published on a domain, by (round, drone); the last one of each wins.
class EstimateCollector {
 public:
  using Estimates = std::map<std::pair<int, int>, msg::PositionEstimate>;
  explicit EstimateCollector(int domain) {
    dds::ParticipantOptions po;
    po.domain = domain;
    po.name = "test estimate reader";
    participant_ = std::make_unique<dds::Participant>(po);
    participant_->reader(dds::kPositionEstimates, [this](const msg::PositionEstimates& b, const auto&) {
      std::lock_guard lock(mutex_);
      for (const auto& e : b.estimates()) estimates_[{static_cast<int>(e.round()), e.drone()}] = e;
    });
  }
  // Waits (bounded) until `count` estimates are in, then stops reading and returns them.
  Estimates wait_for(std::size_t count, std::chrono::milliseconds limit) {
    const auto until = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard lock(mutex_);
        if (estimates_.size() >= count) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    participant_.reset();
    return estimates_;
  }

 private:
  std::mutex mutex_;
  Estimates estimates_;
  std::unique_ptr<dds::Participant> participant_;
};

}  // namespace swarm::test
