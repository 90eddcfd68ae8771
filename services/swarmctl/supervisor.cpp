#include "supervisor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace swarm::cli {

Supervisor::Supervisor(RestartPolicy policy, std::function<void(const std::string&)> log) : policy_(policy), log_(std::move(log)) {}

Supervisor::~Supervisor() { stop_all(); }

std::size_t Supervisor::add(Spec spec) {
  Entry e;
  e.name = std::filesystem::path(spec.log_path).stem().string();
  e.backoff = policy_.first_backoff;
  e.process = std::make_unique<ChildProcess>(spec.argv, spec.env, spec.log_path);
  e.spec = std::move(spec);
  entries_.push_back(std::move(e));
  return entries_.size() - 1;
}

void Supervisor::tick(Clock::time_point now) {
  for (Entry& e : entries_) {
    if (e.exit_status) continue;
    if (e.restart_at) {
      if (now < *e.restart_at) continue;
      e.restart_at.reset();
      ++e.restarts;
      // The dead process could not remove its shared-memory segments; a new participant must not
      // inherit them (`fastdds shm clean` removes only segments nobody holds).
      std::system("fastdds shm clean >/dev/null 2>&1");
      try {
        e.process = std::make_unique<ChildProcess>(e.spec.argv, e.spec.env, e.spec.log_path, "", true);
        log_(fmt::format("event=restarted service={} restarts={} pid={}", e.name, e.restarts, e.process->pid()));
      } catch (const std::exception& ex) {
        e.exit_status = 127;
        gave_up_ = e.name;
        log_(fmt::format("event=restart_failed service={} detail=\"{}\"", e.name, ex.what()));
      }
      continue;
    }
    const auto status = e.process->poll();
    if (!status) continue;
    const bool died = *status >= 128;  // a signal: crash, SIGKILL, OOM
    if (!died || !policy_.on_failure || e.restarts >= policy_.max_restarts) {
      e.exit_status = *status;
      // A service other than the formation has no verdict to give: ending non-zero on its own
      // (a setup error, an exec failure) ends the mission too, instead of a timeout much later.
      if (!died && *status != 0 && e.name.rfind("swarm-formation", 0) != 0) {
        gave_up_ = e.name;
        log_(fmt::format("event=exited service={} status={} detail=\"not restarted: it ended on its own\" log={}", e.name, *status,
                         e.spec.log_path));
        continue;
      }
      if (died) {
        gave_up_ = e.name;
        log_(fmt::format("event=gave_up service={} status={} restarts={} detail=\"{}\"", e.name, *status, e.restarts,
                         policy_.on_failure ? "restart limit reached" : "--restart never"));
      }
      continue;
    }
    e.restart_at = now + e.backoff;
    log_(fmt::format("event=died service={} status={} restart_in_ms={} log={}", e.name, *status, e.backoff.count(), e.spec.log_path));
    e.backoff = std::min(policy_.max_backoff, e.backoff * 2);
  }
}

std::optional<int> Supervisor::exited(std::size_t service) const { return entries_.at(service).exit_status; }

int Supervisor::restarts() const {
  int n = 0;
  for (const Entry& e : entries_) n += e.restarts;
  return n;
}

std::map<std::string, int> Supervisor::restarts_by_service() const {
  std::map<std::string, int> out;
  for (const Entry& e : entries_)
    if (e.restarts) out[e.name] = e.restarts;
  return out;
}

std::vector<std::string> Supervisor::stop_all() {
  std::vector<std::string> unclean;
  for (auto it = entries_.rbegin(); it != entries_.rend(); ++it) {
    if (!it->process) continue;
    if (it->restart_at) {  // dead, waiting for its restart: nothing to stop
      it->restart_at.reset();
      it->exit_status = it->process->poll();
      continue;
    }
    const int status = it->process->stop();
    if (!it->exit_status) it->exit_status = status;
    if (status != 0) unclean.push_back(fmt::format("{} ({})", it->name, status));
  }
  return unclean;
}

}  // namespace swarm::cli
