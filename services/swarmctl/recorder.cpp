#include "recorder.hpp"

#include "recorded_topics.hpp"
#include "swarm/msg/idl_text.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#ifndef SWARM_BUILD
#define SWARM_BUILD "unknown"
#endif

namespace swarm::cli {
namespace {

std::uint64_t unix_ns() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("cannot read scenario {}", path));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Recorder::Recorder(const dds::ParticipantOptions& po, const RecorderOptions& options)
    : options_(options), writer_(options.path, recording::WriterOptions{.compression = options.compression, .chunk_bytes = options.chunk_bytes}) {
  const std::uint64_t now = unix_ns();
  writer_.add_metadata({"silentswarm", {{"recorder", options.recorder_name},
                                        {"domain", std::to_string(po.domain)},
                                        {"start_unix_ns", std::to_string(now)},
                                        {"build", SWARM_BUILD},
                                        {"scenario", options.scenario_path.empty() ? "" : std::filesystem::path(options.scenario_path).filename().string()}}});
  if (!options.scenario_path.empty())
    writer_.add_attachment({now, now, std::filesystem::path(options.scenario_path).filename().string(), "text/x-protobuf-text", read_file(options.scenario_path)});
  participant_ = std::make_unique<dds::Participant>(po);
  dds::for_each_topic([&](const auto& t) { subscribe(t, po.domain); });
  flusher_ = std::thread([this] { flush_old_chunks(); });
}

Recorder::~Recorder() {
  try {
    close();
  } catch (const std::exception& e) {
    spdlog::error("event=record_close_failed error=\"{}\"", e.what());
  }
}

template <class T>
void Recorder::subscribe(const T& topic, int domain) {
  std::uint16_t channel = 0;
  {
    std::lock_guard lock(mutex_);
    // One schema per type: sim/ground_truth and sim/emission share GroundTruth's.
    const std::string type = dds::type_name(topic);
    std::uint16_t schema = 0;
    for (std::uint16_t id = 1; id <= schema_names_.size(); ++id)
      if (schema_names_[id - 1] == type) schema = id;
    if (schema == 0) {
      schema = writer_.add_schema(type, "omgidl", std::string(msg::idl_text()));
      schema_names_.push_back(type);
    }
    channel = writer_.add_channel(schema, std::string(topic.name), "cdr", channel_metadata(topic, domain));
    sequence_.resize(channel + 1u, 0);
  }
  participant_->raw_reader(
      topic, [this, channel, name = std::string(topic.name)](const dds::RawSample& s, const auto& meta) { append(channel, name, s, meta); },
      /*keep_all=*/true);
}

void Recorder::append(std::uint16_t channel, const std::string& topic, const dds::RawSample& sample, const dds::Participant::SampleMeta& meta) {
  std::lock_guard lock(mutex_);
  if (closed_) return;
  // A writer numbers its samples 1, 2, 3...: a gap after the first one taken is a lost sample (the
  // first may come late: a transient-local history starts wherever the writer's history does).
  if (const auto [it, fresh] = last_.emplace(meta.publication_handle, meta.sequence_number); !fresh) {
    if (meta.sequence_number > it->second + 1) dropped_ += static_cast<long>(meta.sequence_number - it->second - 1);
    it->second = std::max(it->second, meta.sequence_number);
  }
  // Log time: when the sample was taken here, not Fast DDS's reception stamp: takes are serialised,
  // so log times are in file order.
  const std::uint64_t log = unix_ns();
  const auto publish = static_cast<std::uint64_t>(std::max<std::int64_t>(meta.source_timestamp_ns, 0));
  try {
    if (!writer_.chunk_open()) chunk_opened_ = std::chrono::steady_clock::now();
    writer_.write({channel, ++sequence_[channel], log, publish}, sample.cdr);
    ++per_topic_[topic];
  } catch (const std::exception& e) {
    if (failed_++ == 0) spdlog::error("event=record_write_failed error=\"{}\"", e.what());
  }
}

void Recorder::flush_old_chunks() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, options_.chunk_age / 4);
    if (stopping_ || !writer_.chunk_open() || std::chrono::steady_clock::now() - chunk_opened_ < options_.chunk_age) continue;
    try {
      writer_.flush();
    } catch (const std::exception& e) {
      if (failed_++ == 0) spdlog::error("event=record_write_failed error=\"{}\"", e.what());
    }
  }
}

void Recorder::close() {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    stopping_ = true;
  }
  wake_.notify_all();
  if (flusher_.joinable()) flusher_.join();
  participant_.reset();  // no sample arrives after this
  std::lock_guard lock(mutex_);
  closed_ = true;
  writer_.close();
}

long Recorder::records() const {
  std::lock_guard lock(mutex_);
  return static_cast<long>(writer_.messages());
}

long Recorder::failed_writes() const {
  std::lock_guard lock(mutex_);
  return failed_;
}

long Recorder::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

std::map<std::string, long> Recorder::per_topic() const {
  std::lock_guard lock(mutex_);
  return per_topic_;
}

dds::ParticipantOptions recorder_participant(int domain, const std::string& name) {
  dds::ParticipantOptions po;
  po.domain = domain;
  po.name = name;
  po.user_data = "swarmctl";
  po.identity = "recorder";
  po.lease = dds::kLivelinessLease;
  return po;
}

std::string recording_report(const Recorder& r) {
  return fmt::format("recorded {} samples to {} ({} dropped{}): {}", r.records(), r.path(), r.dropped(),
                     r.failed_writes() ? fmt::format(", {} writes FAILED", r.failed_writes()) : "", topic_counts(r.per_topic()));
}

std::string topic_counts(const std::map<std::string, long>& per_topic) {
  std::string text;
  for (const auto& [topic, n] : per_topic) text += fmt::format("{}{} {}", text.empty() ? "" : ", ", topic, n);
  return text.empty() ? "nothing" : text;
}

}  // namespace swarm::cli
