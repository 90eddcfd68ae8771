#pragma once
// Test support for recorded missions: a recording by topic, the listeners' measurements per round,
// how many of them positioning used per round (its round log), and a reader collecting the
// estimates a positioning service publishes.

#include "swarm/dds/participant.hpp"
#include "recorded_topics.hpp"
#include "swarm/recording/mcap_reader.hpp"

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

// A topic's samples in a recording, decoded with the generated type support, with their log and
// publish times. With `expect_indexed`, a file without a summary is a test failure.
template <class T>
struct Recorded {
  std::vector<typename T::Type> samples;
  std::vector<std::uint64_t> log_times, publish_times;
};
template <class T>
Recorded<T> read_topic(const std::string& path, const T& topic, bool expect_indexed = true) {
  Recorded<T> out;
  const recording::McapReader reader(path);
  if (expect_indexed) {
    EXPECT_TRUE(reader.indexed()) << path << ": " << reader.scan_reason();
  }
  EXPECT_TRUE(reader.damage().empty()) << path;
  reader.read({.topics = {std::string(topic.name)}}, [&](const recording::Message& m) {
    const auto sample = cli::decode(topic, m);
    EXPECT_TRUE(sample.has_value()) << topic.name << " message " << m.header.sequence << " does not decode";
    if (!sample) return;
    out.samples.push_back(*sample);
    out.log_times.push_back(m.header.log_time);
    out.publish_times.push_back(m.header.publish_time);
  });
  return out;
}

// The entries of recorded swarm/position_estimates samples by (round, drone); a later sample's entry
// wins (the muster's answers are cumulative: the last names every drone heard).
inline std::map<std::pair<int, int>, msg::PositionEstimate> recorded_estimates(const std::vector<msg::PositionEstimates>& samples) {
  std::map<std::pair<int, int>, msg::PositionEstimate> out;
  for (const auto& r : samples)
    for (const auto& e : r.estimates()) out[{static_cast<int>(e.round()), e.drone()}] = e;
  return out;
}

// Listeners' measurements per round (not the musters of round 0).
inline std::map<int, long> measurements_per_round(const std::vector<msg::BearingMeasurement>& measurements) {
  std::map<int, long> out;
  for (const auto& m : measurements)
    if (m.round() > 0) ++out[static_cast<int>(m.round())];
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
