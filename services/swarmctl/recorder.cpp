#include "recorder.hpp"


#include <fmt/format.h>
#include <spdlog/spdlog.h>


namespace swarm::cli {
Recorder::Recorder(const dds::ParticipantOptions& po, const RecorderOptions& options)
    : options_(options),
      file_(options.path, RecordingInfo{po.domain, options.recorder_name, options.scenario_path},
            recording::WriterOptions{.compression = options.compression, .chunk_bytes = options.chunk_bytes}) {
  per_channel_.assign(file_.channels().size() + 1, 0);
  participant_ = std::make_unique<dds::Participant>(po);
  dds::for_each_topic([&](const auto& t) { subscribe(t); });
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
void Recorder::subscribe(const T& topic) {
  participant_->raw_reader(
      topic, [this, channel = file_.channel(topic)](const dds::RawSample& s, const auto& meta) { append(channel, s, meta); },
      /*keep_all=*/true);
}

void Recorder::append(std::uint16_t channel, const dds::RawSample& sample, const dds::Participant::SampleMeta& meta) {
  std::lock_guard lock(mutex_);
  // A writer numbers its samples 1, 2, 3...: whatever of the range from the first to the last one
  // taken never arrived is lost. (A reader takes a keyed topic instance by instance, not in sequence
  // order, so the range is kept, not the last number; the first may come late: a transient-local
  // history starts wherever the writer's history does.)
  auto& w = writers_[meta.publication_handle];
  if (w.count++ == 0) w.first = w.last = meta.sequence_number;
  w.first = std::min(w.first, meta.sequence_number);
  w.last = std::max(w.last, meta.sequence_number);
  // Log time: when the sample reached this reader (Fast DDS's reception stamp; now, if it has none).
  const std::uint64_t log = meta.reception_timestamp_ns > 0 ? static_cast<std::uint64_t>(meta.reception_timestamp_ns) : now_unix_ns();
  const auto publish = static_cast<std::uint64_t>(std::max<std::int64_t>(meta.source_timestamp_ns, 0));
  try {
    if (!file_.writer().chunk_open()) chunk_opened_ = std::chrono::steady_clock::now();
    file_.write(channel, sample.cdr, log, publish);
    ++per_channel_[channel];
  } catch (const std::exception& e) {
    if (failed_++ == 0) spdlog::error("event=record_write_failed error=\"{}\"", e.what());
  }
}

void Recorder::flush_old_chunks() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, options_.chunk_age / 4);
    if (stopping_ || !file_.writer().chunk_open() || std::chrono::steady_clock::now() - chunk_opened_ < options_.chunk_age) continue;
    try {
      file_.writer().flush();
    } catch (const std::exception& e) {
      if (failed_++ == 0) spdlog::error("event=record_write_failed error=\"{}\"", e.what());
    }
  }
}

void Recorder::close() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;  // closed, or being closed by another thread
    stopping_ = true;
  }
  wake_.notify_all();
  if (flusher_.joinable()) flusher_.join();
  participant_.reset();  // no sample arrives after this
  std::lock_guard lock(mutex_);
  file_.writer().close();
}

long Recorder::records() const {
  std::lock_guard lock(mutex_);
  return static_cast<long>(file_.writer().messages());
}

long Recorder::failed_writes() const {
  std::lock_guard lock(mutex_);
  return failed_;
}

long Recorder::dropped() const {
  std::lock_guard lock(mutex_);
  std::uint64_t n = file_.writer().lost();
  for (const auto& [handle, w] : writers_) n += (w.last - w.first + 1) - w.count;
  return static_cast<long>(n);
}

std::map<std::string, long> Recorder::per_topic() const {
  std::lock_guard lock(mutex_);
  std::map<std::string, long> out;
  for (const auto& [topic, channel] : file_.channels())
    if (per_channel_[channel] > 0) out[topic] = per_channel_[channel];
  return out;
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
