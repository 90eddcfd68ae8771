#pragma once
// A child process of `swarmctl run`: started with its own environment and its stderr in a log file,
// stopped by pid (SIGTERM, then SIGKILL after a grace period), always reaped.

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace swarm::cli {

class ChildProcess {
 public:
  // argv[0] is the executable path. `env` entries override the parent's environment.
  // stdout goes to `stdout_path` when given, else to /dev/null. `append_log`: a restarted service
  // continues its log instead of replacing it.
  ChildProcess(std::vector<std::string> argv, const std::map<std::string, std::string>& env, const std::string& log_path,
               const std::string& stdout_path = "", bool append_log = false);
  ~ChildProcess();  // stops and reaps if still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::string& log_path() const { return log_path_; }
  // The exit status if it has exited (reaps it); signals give 128 + signal number.
  std::optional<int> poll();
  // SIGTERM, wait up to `grace`, then SIGKILL. Returns the exit status.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));

 private:
  std::string name_;
  std::string log_path_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

}  // namespace swarm::cli
