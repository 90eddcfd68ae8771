#include "recorder.hpp"

#include "recording_convert.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace swarm::cli {
namespace {

recording::Header make_header(int domain, const std::string& recorder_name, const std::string& scenario_path) {
  recording::Header h;
  h.set_domain(domain);
  h.set_recorder(recorder_name);
  if (!scenario_path.empty()) {
    std::ifstream in(scenario_path);
    if (!in) throw std::runtime_error(fmt::format("cannot read scenario {}", scenario_path));
    std::stringstream text;
    text << in.rdbuf();
    h.set_scenario_name(std::filesystem::path(scenario_path).filename().string());
    h.set_scenario_text(text.str());
  }
  h.set_start_unix_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  return h;
}

}  // namespace

Recorder::Recorder(dds::Participant& participant, const std::string& path, int domain, const std::string& recorder_name,
                   const std::string& scenario_path)
    : path_(path), start_(Clock::now()), writer_(path, make_header(domain, recorder_name, scenario_path)) {
  subscribe(participant, dds::kEmitterSchedule);
  subscribe(participant, dds::kEmitterAnnouncement);
  subscribe(participant, dds::kBearingMeasurement);
  subscribe(participant, dds::kPositionEstimate);
  subscribe(participant, dds::kMotionCommand);
  subscribe(participant, dds::kFormationStatus);
  subscribe(participant, dds::kGroundTruth);
}

template <class T>
void Recorder::subscribe(dds::Participant& participant, const T& topic) {
  const std::string name(topic.name);
  participant.reader(topic, [this, name](const typename T::Type& sample, const auto&) {
    recording::Record r;
    r.set_receive_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start_).count());
    r.set_topic(name);
    set_sample(r, sample);
    std::lock_guard lock(mutex_);
    try {
      writer_.append(r);
      ++per_topic_[name];
    } catch (const std::exception& e) {
      if (failed_++ == 0) spdlog::error("event=record_write_failed error=\"{}\"", e.what());
    }
  });
}

long Recorder::records() const {
  std::lock_guard lock(mutex_);
  return writer_.records();
}

long Recorder::failed_writes() const {
  std::lock_guard lock(mutex_);
  return failed_;
}

std::string topic_counts(const std::map<std::string, long>& per_topic) {
  std::string text;
  for (const auto& [topic, n] : per_topic) text += fmt::format("{}{} {}", text.empty() ? "" : ", ", topic, n);
  return text.empty() ? "nothing" : text;
}

std::map<std::string, long> Recorder::per_topic() const {
  std::lock_guard lock(mutex_);
  return per_topic_;
}

}  // namespace swarm::cli
