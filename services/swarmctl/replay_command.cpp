#include "replay_command.hpp"

#include "channels.hpp"

#include "recorder.hpp"
#include "recording_convert.hpp"
#include "run_command.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/shutdown.hpp"
#include "swarm/recording/production_order.hpp"
#include "swarm/recording/recording_file.hpp"

#include <fmt/format.h>

#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <ostream>
#include <thread>

namespace swarm::cli {
namespace {

using Clock = std::chrono::steady_clock;

// One writer per replayed topic: publishes a record's sample, reports matches, flushes at the end.
struct Publisher {
  std::function<bool(const recording::Record&)> publish;  // false: the record holds another topic's sample
  std::function<int()> matched;
  std::function<bool(std::chrono::milliseconds)> flush;
};

template <class T, class Proto>
Publisher publisher(dds::Participant& p, const T& topic, const Proto& (recording::Record::*get)() const,
                bool (recording::Record::*has)() const) {
  auto writer = std::make_shared<dds::Participant::Writer<typename T::Type>>(p.writer(topic));
  return Publisher{[writer, get, has](const recording::Record& r) {
                   if (!(r.*has)()) return false;
                   writer->write(from_proto((r.*get)()));
                   return true;
                 },
                 [writer] { return writer->matched(); }, [writer](std::chrono::milliseconds t) { return writer->wait_acknowledged(t); }};
}

}  // namespace

int run_replay(const ReplayOptions& o, std::ostream& out, std::ostream& err) {
  if (!o.as_fast_as_possible && !(o.speed > 0)) {
    err << "swarmctl replay: --speed must be positive\n";
    return 2;
  }
  recording::RecordingReader reader(o.path);
  if (reader.error()) {
    err << "swarmctl replay: " << *reader.error() << "\n";
    return 2;
  }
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

  std::map<std::string, Publisher> all;
  std::set<std::string_view> known;
  auto add = [&](const auto& topic, auto get, auto has) {
    known.insert(topic.name);
    if (o.topics.empty() || std::count(o.topics.begin(), o.topics.end(), topic.name) > 0)
      all.emplace(std::string(topic.name), publisher(*participant, topic, get, has));
  };
  for_each_channel([&](const auto& c) { add(c.topic, c.get, c.has); });
  for (const auto& t : o.topics)
    if (!known.count(t)) {
      err << fmt::format("swarmctl replay: unknown topic '{}'\n", t);
      return 2;
    }

  // Late subscribers would only get each writer's last samples: give them a moment to match first.
  const auto match_until = Clock::now() + std::chrono::milliseconds(static_cast<long>(o.wait_subscribers_s * 1000));
  while (Clock::now() < match_until && !stop) {
    bool every = true;
    for (const auto& [name, c] : all) every = every && c.matched() > 0;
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
  long skipped = 0;
  const auto start = Clock::now();
  recording::ProductionOrder order(reader, static_cast<std::int64_t>(o.reorder_window_s * 1e9));
  recording::Record r;
  std::int64_t due_ns = 0;
  while (!stop && order.next(r, due_ns)) {
    const auto it = all.find(r.topic());
    if (it == all.end()) continue;
    if (!o.as_fast_as_possible) {
      const auto due = start + std::chrono::nanoseconds(static_cast<long long>(static_cast<double>(due_ns) / o.speed));
      std::unique_lock lock(mutex);
      cv.wait_until(lock, due, [&] { return stop.load(); });
      if (stop) break;
    }
    if (it->second.publish(r)) ++published[r.topic()];
    else ++skipped;  // a record whose topic and sample disagree: not published
  }
  for (auto& [name, c] : all) c.flush(std::chrono::seconds(5));
  const double took = std::chrono::duration<double>(Clock::now() - start).count();
  participant.reset();

  long total = 0;
  for (const auto& [t, n] : published) total += n;
  out << fmt::format("replayed {} samples from {} in {:.2f} s: {}\n", total, o.path, took, topic_counts(published));
  if (skipped) err << fmt::format("swarmctl replay: {} records skipped (sample does not match its topic)\n", skipped);
  if (stop) {
    err << "swarmctl replay: interrupted\n";
    return 130;
  }
  if (reader.error()) {
    err << "swarmctl replay: " << *reader.error() << "\n";
    return 1;
  }
  if (reader.truncated()) err << "swarmctl replay: warning: " << reader.summary() << "\n";
  return 0;
}

}  // namespace swarm::cli
