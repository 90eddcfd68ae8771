#pragma once
// `swarmctl run`'s supervisor: starts the mission's services and restarts one that dies, so that a
// crashed process does not cost the swarm its mission. "Dies" is ended by a signal (a
// crash, SIGKILL, the OOM killer: exit status 128 + n); a service that exits on its own (the
// formation's verdict, a setup error) is not restarted. Restarts wait a backoff that doubles from
// `first_backoff` up to `max_backoff`, at most `max_restarts` per service; past that the supervisor
// gives up and `swarmctl run` ends with exit_service_failed. Restarted services append to their log.

#include "child_process.hpp"

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarm::cli {

struct RestartPolicy {
  bool on_failure = true;  // --restart on-failure (default) | never
  int max_restarts = 5;    // per service
  std::chrono::milliseconds first_backoff{200};
  std::chrono::milliseconds max_backoff{5000};
};

class Supervisor {
 public:
  using Clock = std::chrono::steady_clock;
  struct Spec {
    std::vector<std::string> argv;  // argv[0]: the executable's path
    std::map<std::string, std::string> env;
    std::string log_path;
  };
  // `log` receives one line per event (died, restarting, gave up).
  Supervisor(RestartPolicy policy, std::function<void(const std::string&)> log);
  ~Supervisor();

  // Starts the service now; throws std::runtime_error when it cannot be started.
  std::size_t add(Spec spec);
  // Reaps what died and restarts what is due. Call often (the run loop's 20 ms tick).
  void tick(Clock::time_point now);
  // The exit status of a service that ended on its own (and is not restarted), else nullopt.
  [[nodiscard]] std::optional<int> exited(std::size_t service) const;
  [[nodiscard]] const ChildProcess& process(std::size_t service) const { return *entries_.at(service).process; }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] int restarts() const;
  [[nodiscard]] std::map<std::string, int> restarts_by_service() const;
  // The service it gave up on (restart limit reached, or --restart never), if any.
  [[nodiscard]] const std::optional<std::string>& gave_up() const { return gave_up_; }
  // Stops every service, last started first; returns "name (status)" of those that did not exit 0.
  std::vector<std::string> stop_all();

 private:
  struct Entry {
    Spec spec;
    std::string name;  // e.g. swarm-drone-3 (from the log file's name)
    std::unique_ptr<ChildProcess> process;
    int restarts = 0;
    std::chrono::milliseconds backoff{};
    std::optional<Clock::time_point> restart_at;
    std::optional<int> exit_status;  // ended on its own
  };

  RestartPolicy policy_;
  std::function<void(const std::string&)> log_;
  std::vector<Entry> entries_;
  std::optional<std::string> gave_up_;
};

}  // namespace swarm::cli
