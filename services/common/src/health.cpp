#include "swarm/dds/health.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>

namespace swarm::dds::health {
namespace {

// One health file per process; beats come from the service's one logic thread, enable/disable from main.
struct State {
  std::mutex mutex;
  std::string path, service;
  long beats = 0;
  Clock::time_point last{};
  std::atomic<bool> on{false};
};
State& state() {
  static State s;
  return s;
}

// Write-then-rename: a reader never sees a half-written file.
void write(State& s) {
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
  s.last = Clock::now();
}

}  // namespace

void enable(const std::string& path, const std::string& service) {
  if (path.empty()) return;
  State& s = state();
  std::lock_guard lock(s.mutex);
  s.path = path;
  s.service = service;
  s.last = {};  // due at once: the first beat comes from the logic thread, once it runs
  s.on = true;
}

void disable() {
  State& s = state();
  std::lock_guard lock(s.mutex);
  if (!s.on) return;
  s.on = false;
  std::error_code ec;
  std::filesystem::remove(s.path, ec);
}

void beat() {
  State& s = state();
  if (!s.on) return;
  std::lock_guard lock(s.mutex);
  if (s.on && Clock::now() - s.last >= kPeriod) write(s);
}

Clock::time_point next_beat() {
  State& s = state();
  if (!s.on) return Clock::time_point::max();
  std::lock_guard lock(s.mutex);
  return s.last + kPeriod;
}

}  // namespace swarm::dds::health
