#include "swarm/dds/health.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>

namespace swarm::dds::health {
namespace {

using Rep = Clock::duration::rep;
constexpr Rep kOff = std::numeric_limits<Rep>::max();

// One health file per process; beats come from the service's one logic thread, enable/disable from
// main. `due` is read on every event-loop iteration, so it is an atomic, not behind the mutex.
struct State {
  std::mutex mutex;
  std::string path, service;
  long beats = 0;
  std::atomic<Rep> due{kOff};  // when the next beat is due (time since the clock's epoch); kOff: off
};
State& state() {
  static State s;
  return s;
}

// Write-then-rename: a reader never sees a half-written file. A failed write is retried a period
// later, not at once (the event loop would spin on it).
void write(State& s) {
  s.due = (Clock::now() + kPeriod).time_since_epoch().count();
  const std::string tmp = s.path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << fmt::format("service={} pid={} beats={}\n", s.service, ::getpid(), ++s.beats);
    if (!f) {
      spdlog::warn("event=health_write_failed path={}", s.path);
      return;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, s.path, ec);
  if (ec) spdlog::warn("event=health_write_failed path={} error=\"{}\"", s.path, ec.message());
}

}  // namespace

void enable(const std::string& path, const std::string& service) {
  if (path.empty()) return;
  State& s = state();
  std::lock_guard lock(s.mutex);
  s.path = path;
  s.service = service;
  s.due = 0;  // due at once: the first beat comes from the logic thread, once it runs
}

void disable() {
  State& s = state();
  std::lock_guard lock(s.mutex);
  if (s.due == kOff) return;
  s.due = kOff;
  std::error_code ec;
  std::filesystem::remove(s.path, ec);
}

void beat() {
  State& s = state();
  if (Clock::now() < next_beat()) return;
  std::lock_guard lock(s.mutex);
  if (s.due != kOff && Clock::now() >= next_beat()) write(s);
}

Clock::time_point next_beat() { return Clock::time_point(Clock::duration(state().due.load())); }

}  // namespace swarm::dds::health
