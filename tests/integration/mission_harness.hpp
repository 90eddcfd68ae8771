#pragma once
// Multi-process test harness: every test gets its own DDS domain and log folder, runs the real
// service binaries as child processes on the loopback-only profile (nothing leaves 127.0.0.1), and
// stops them by pid. Every wait is bounded.

#include "child_process.hpp"
#include "mission_observer.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace swarm::test {

inline const std::string kBin = SWARM_BIN_DIR;
inline const std::string kScenarios = std::string(SWARM_SOURCE_DIR) + "/scenarios/";
inline const std::string kProfile = std::string(SWARM_SOURCE_DIR) + "/deploy/fastdds/loopback.xml";

using Clock = std::chrono::steady_clock;

// A file of JSON lines (swarmctl --json output), parsed; empty lines skipped.
inline std::vector<nlohmann::json> json_lines(const std::string& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

class Harness {
 public:
  Harness() : domain_(10 + static_cast<int>(::getpid() % 200)) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    log_dir_ = std::filesystem::temp_directory_path() / ("swarm-it-" + std::to_string(::getpid()) + "-" + info->name());
    std::filesystem::create_directories(log_dir_);
    env_ = {{"SWARM_DOMAIN_ID", std::to_string(domain_)}, {"FASTRTPS_DEFAULT_PROFILES_FILE", kProfile}};
    ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", kProfile.c_str(), 1);  // this process's own participants too
    shm_before_ = shm_segments();
  }

  // Fast DDS's entries in /dev/shm.
  static std::set<std::string> shm_segments() {
    std::set<std::string> out;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
      const std::string name = e.path().filename().string();
      if (name.find("fastrtps_") != std::string::npos || name.find("fast_datasharing_") != std::string::npos) out.insert(name);
    }
    return out;
  }
  ~Harness() {
    stop_all();
    if (sigkilled_) remove_segments_left_by_the_killed();
  }
  // Sends SIGKILL to a child. A killed process cannot delete its Fast DDS shared-memory segments
  // (transport ports, data-sharing pools): the harness removes the ones that appeared during the
  // test once every child is stopped (DDS tests run one at a time, so nobody else owns them).
  void sigkill(pid_t pid) {
    sigkilled_ = true;
    ::kill(pid, SIGKILL);
  }
  // Stops every child, last started first (SIGTERM, then SIGKILL after the grace).
  void stop_all() {
    for (auto it = children_.rbegin(); it != children_.rend(); ++it) (*it)->stop();
  }

  [[nodiscard]] int domain() const { return domain_; }
  [[nodiscard]] std::string log(const std::string& name) const { return (log_dir_ / (name + ".log")).string(); }

  // `env` adds to (or overrides) the harness's environment for this child.
  cli::ChildProcess& start(const std::string& log_name, std::vector<std::string> argv, const std::string& stdout_path = "",
                           const std::map<std::string, std::string>& env = {}) {
    argv[0] = kBin + "/" + argv[0];
    return start_external(log_name, std::move(argv), stdout_path, env);
  }
  // A program that is not ours (argv[0] is a path), e.g. a browser.
  cli::ChildProcess& start_external(const std::string& log_name, std::vector<std::string> argv, const std::string& stdout_path = "",
                                    const std::map<std::string, std::string>& env = {}) {
    std::map<std::string, std::string> all = env;
    all.insert(env_.begin(), env_.end());  // insert keeps the entries of `env`
    children_.push_back(std::make_unique<cli::ChildProcess>(argv, all, log(log_name), stdout_path));
    return *children_.back();
  }
  cli::ChildProcess& positioning(const std::string& scenario, std::vector<std::string> extra = {}) {
    std::vector<std::string> a{"swarm-positioning", "--scenario", kScenarios + scenario};
    a.insert(a.end(), extra.begin(), extra.end());
    return start("swarm-positioning", a);
  }
  cli::ChildProcess& formation(const std::string& scenario, std::vector<std::string> extra = {}) {
    std::vector<std::string> a{"swarm-formation", "--scenario", kScenarios + scenario};
    a.insert(a.end(), extra.begin(), extra.end());
    return start("swarm-formation", a);
  }
  cli::ChildProcess& drone(const std::string& scenario, int id) {
    return start("swarm-drone-" + std::to_string(id), {"swarm-drone-sim", "--scenario", kScenarios + scenario, "--id", std::to_string(id)});
  }

  // Waits (bounded) for a child to exit; nullopt on timeout.
  static std::optional<int> wait_exit(cli::ChildProcess& p, std::chrono::seconds limit) {
    const auto until = Clock::now() + limit;
    while (Clock::now() < until) {
      if (const auto rc = p.poll()) return rc;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return std::nullopt;
  }

  [[nodiscard]] std::string read(const std::string& log_name) const {
    std::ifstream in(log(log_name));
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  // Count of "key=value" for the last line containing `event`.
  [[nodiscard]] long field(const std::string& log_name, const std::string& event, const std::string& key) const {
    std::stringstream in(read(log_name));
    std::string line, last;
    while (std::getline(in, line))
      if (line.find("event=" + event) != std::string::npos) last = line;
    const auto at = last.find(" " + key + "=");
    return at == std::string::npos ? -1 : std::stol(last.substr(at + key.size() + 2));
  }

 private:
  void remove_segments_left_by_the_killed() const {
    std::error_code ec;
    for (const auto& name : shm_segments())
      if (!shm_before_.count(name)) std::filesystem::remove(std::filesystem::path("/dev/shm") / name, ec);
  }

  int domain_;
  std::set<std::string> shm_before_;
  bool sigkilled_ = false;
  std::filesystem::path log_dir_;
  std::map<std::string, std::string> env_;
  std::vector<std::unique_ptr<cli::ChildProcess>> children_;
};

// The test's own window on the mission: status and truth through a MissionObserver.
// deploy/security/make-pki.sh into the test's log folder (`extra`: more options); the directory.
inline std::string make_pki(Harness& h, const std::string& name, const std::string& extra = "") {
  const std::string dir = std::filesystem::path(h.log("x")).parent_path() / name;
  const std::string cmd = "'" + std::string(SWARM_SOURCE_DIR) + "/deploy/security/make-pki.sh' --dir '" + dir + "' --drones 10 " + extra + " > '" +
                          h.log("make-pki-" + name) + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << h.read("make-pki-" + name);
  return dir;
}

class Watcher {
 public:
  Watcher(int domain, const control::Formation& formation) : observer_(formation) {
    dds::ParticipantOptions po;
    po.domain = domain;
    po.name = "test watcher";
    po.identity = "recorder";  // secure mode: it reads sim/ground_truth (plain mode ignores it)
    participant_ = std::make_unique<dds::Participant>(po);
    participant_->reader(dds::kFormationStatus, [this](const msg::FormationStatus& s, const auto&) {
      loop_.post([this, s] {
        observer_.on_status(s);
        last_status_ = s;
      });
    });
    participant_->reader(dds::kGroundTruth, [this](const msg::GroundTruth& g, const auto&) { loop_.post([this, g] { observer_.on_truth(g); }); });
  }
  ~Watcher() { participant_.reset(); }

  // Pumps events until `done` or the limit; returns whether `done` became true.
  bool pump_until(const std::function<bool()>& done, std::chrono::milliseconds limit) {
    const auto until = Clock::now() + limit;
    while (Clock::now() < until) {
      loop_.run_until(Clock::now() + std::chrono::milliseconds(20));
      while (auto r = observer_.next()) rounds_.push_back(*r);
      if (done()) return true;
    }
    return false;
  }

  dds::Participant& participant() { return *participant_; }
  [[nodiscard]] const std::vector<sim::RoundRecord>& rounds() const { return rounds_; }
  [[nodiscard]] const std::optional<msg::FormationStatus>& last_status() const { return last_status_; }
  [[nodiscard]] const cli::MissionObserver& observer() const { return observer_; }
  dds::EventLoop& loop() { return loop_; }

 private:
  dds::EventLoop loop_;
  cli::MissionObserver observer_;
  std::vector<sim::RoundRecord> rounds_;
  std::optional<msg::FormationStatus> last_status_;
  std::unique_ptr<dds::Participant> participant_;
};

}  // namespace swarm::test
