#include "recorder.hpp"

#include "channels.hpp"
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
  for_each_channel([&](const auto& c) { subscribe(participant, c); });
}

template <class C>
void Recorder::subscribe(dds::Participant& participant, const C& c) {
  const std::string name(c.topic.name);
  participant.reader(c.topic, [this, name, set = c.set](const typename C::Sample& sample, const auto&) {
    recording::Record r;
    r.set_receive_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start_).count());
    r.set_topic(name);
    *(r.*set)() = to_proto(sample);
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
