#include "replay_command.hpp"

#include "recorded_topics.hpp"
#include "recorder.hpp"
#include "run_command.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/shutdown.hpp"
#include "swarm/recording/production_order.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <thread>

namespace swarm::cli {
namespace {

using Clock = std::chrono::steady_clock;

// One writer per replayed channel, of the topic (and so the type and QoS) the channel was recorded from.
struct Publisher {
  std::shared_ptr<dds::Participant::Writer<dds::RawSample>> writer;
  std::string topic;
};

}  // namespace

int run_replay(const ReplayOptions& o, std::ostream& out, std::ostream& err) {
  if (!o.as_fast_as_possible && !(o.speed > 0)) {
    err << "swarmctl replay: --speed must be positive\n";
    return 2;
  }
  OpenRecording file;
  try {
    file = open_recording(o.path, o.range);
  } catch (const std::exception& e) {
    err << "swarmctl replay: " << e.what() << "\n";
    return 2;
  }
  const auto& reader = file.reader;
  const recording::Query& query = file.query;
  if (!reader->indexed()) err << fmt::format("swarmctl replay: warning: {} is not indexed ({}): replaying its complete chunks\n", o.path, reader->scan_reason());
  if (!o.profile.empty()) ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", o.profile.c_str(), 1);
  else if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); !env || !*env)
    if (const std::string d = default_profile(); !d.empty()) ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", d.c_str(), 1);

  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable cv;
  dds::SignalWatcher watcher([&](int) {
    stop = true;
    cv.notify_all();
  });
  dds::ParticipantOptions po;
  po.domain = dds::resolve_domain(o.domain);
  po.name = "swarmctl replay";
  po.user_data = "swarmctl";
  po.identity = "replay";  // no role of make-pki.sh's: replay is a plain-mode tool
  auto participant = std::make_unique<dds::Participant>(po);

  // A writer for every recorded channel whose topic this build knows (by name and type).
  std::map<std::uint16_t, Publisher> publishers;
  std::vector<std::string> unknown;
  for (const auto& [id, c] : reader->channels()) {
    if (!query.topics.empty() && std::find(query.topics.begin(), query.topics.end(), c.topic) == query.topics.end()) continue;
    bool known = false;
    dds::for_each_topic([&](const auto& t) {
      if (t.name != c.topic) return;
      const auto s = reader->schemas().find(c.schema_id);
      if (c.message_encoding != "cdr" || s == reader->schemas().end() || s->second.name != dds::type_name(t)) return;
      publishers.emplace(id, Publisher{std::make_shared<dds::Participant::Writer<dds::RawSample>>(participant->raw_writer(t)), c.topic});
      known = true;
    });
    if (!known) unknown.push_back(c.topic);
  }
  for (const auto& t : unknown)
    err << fmt::format("swarmctl replay: {}: not a topic of this build (or another type): not replayed\n", t);
  if (publishers.empty()) {
    err << "swarmctl replay: nothing to replay\n";
    return 2;
  }

  // Late subscribers would only get each writer's last samples: give them a moment to match first.
  const auto match_until = Clock::now() + std::chrono::milliseconds(static_cast<long>(o.wait_subscribers_s * 1000));
  while (Clock::now() < match_until && !stop) {
    bool every = true;
    for (const auto& [id, p] : publishers) every = every && p.writer->matched() > 0;
    if (every) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // A writer reports a match before the reader has matched it back; samples written in between
  // reach that reader late (with the history, after a heartbeat) and can overtake nothing they
  // should: on another topic, the next round's schedule would arrive first and close the round.
  {
    std::unique_lock lock(mutex);
    cv.wait_for(lock, std::chrono::milliseconds(static_cast<long>(o.delay_s * 1000)), [&] { return stop.load(); });
  }

  std::map<std::string, long> published;
  const auto start = Clock::now();
  // Paced from the start of the range replayed.
  const std::uint64_t origin = std::max(query.start, recording_start_ns(*reader));
  recording::ProductionOrder order(origin, static_cast<std::int64_t>(o.reorder_window_s * 1e9));
  dds::RawSample sample;
  auto publish_due = [&](bool draining) {
    recording::DueMessage m;
    while (!stop && order.pop(m, draining)) {
      if (!o.as_fast_as_possible) {
        const auto due = start + std::chrono::nanoseconds(static_cast<long long>(static_cast<double>(m.due_ns) / o.speed));
        std::unique_lock lock(mutex);
        cv.wait_until(lock, due, [&] { return stop.load(); });
        if (stop) return;
      }
      auto& p = publishers.at(m.header.channel_id);
      sample.cdr = std::move(m.data);
      if (p.writer->write(sample)) ++published[p.topic];
    }
  };
  int rc = 0;
  try {
    reader->read(query, [&](const recording::Message& m) {
      if (stop || !publishers.count(m.header.channel_id)) return;
      order.push(m);
      publish_due(false);
    });
    publish_due(true);
  } catch (const std::exception& e) {
    err << "swarmctl replay: " << e.what() << "\n";
    publish_due(true);  // what was read before the damage still goes out
    rc = 1;
  }
  // A scanned file's damaged chunks were left out: replayed without them, and said so.
  for (const auto& d : reader->damage()) {
    err << fmt::format("swarmctl replay: {} at byte {}: {}\n", o.path, d.offset, d.what);
    rc = 1;
  }
  for (auto& [id, p] : publishers) p.writer->wait_acknowledged(std::chrono::seconds(5));
  const double took = std::chrono::duration<double>(Clock::now() - start).count();
  participant.reset();

  long total = 0;
  for (const auto& [t, n] : published) total += n;
  out << fmt::format("replayed {} samples from {} in {:.2f} s: {}\n", total, o.path, took, topic_counts(published));
  if (stop) {
    err << "swarmctl replay: interrupted\n";
    return 130;
  }
  return rc;
}

}  // namespace swarm::cli
