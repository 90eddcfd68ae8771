// Faults (issue 13): a service killed with SIGKILL and started again rejoins the running mission.
// The real binaries over the loopback-only profile, one domain per test (mission_harness.hpp).
#include "mission_harness.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/scenario/scenario_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <thread>

namespace swarm::test {
namespace {

using namespace std::chrono_literals;

control::Formation formation_of(const std::string& name) {
  scenario::Scenario s;
  const auto e = scenario::load_scenario(kScenarios + name, s);
  EXPECT_FALSE(e.has_value()) << (e ? e->what() : "");
  return control::formation_from_spec(s.formation());
}

// latency-10: ten drones, noise, a tolerance it never reaches: rounds go on until they are stopped.
const std::string kEndless = "../bench/scenarios/latency-10.textproto";

// What a supervisor does before restarting a killed service (swarmctl run does it): the dead
// process's shared-memory ports stay behind, and a restarted participant that opens the same port
// receives nothing over it.
void clean_shared_memory() { std::system("fastdds shm clean >/dev/null 2>&1"); }

// Which rounds got a located estimate (status OK) from positioning, and how many.
struct EstimateLog {
  std::mutex mutex;
  std::map<int, int> located;  // round → drones with a fix
  int latest_schedule = 0;
};

TEST(Fault, PositioningKilledAndRestartedRejoinsWithinTwoRounds) {
  Harness h;
  Watcher w(h.domain(), formation_of(kEndless));
  EstimateLog log;
  w.participant().reader(dds::kPositionEstimate, [&](const msg::PositionEstimate& e, const auto&) {
    std::lock_guard lock(log.mutex);
    if (e.status() == msg::ESTIMATE_OK) ++log.located[static_cast<int>(e.round())];
  });
  w.participant().reader(dds::kEmitterSchedule, [&](const msg::EmitterSchedule& s, const auto&) {
    std::lock_guard lock(log.mutex);
    log.latest_schedule = std::max(log.latest_schedule, static_cast<int>(s.round()));
  });
  auto latest = [&] { std::lock_guard lock(log.mutex); return log.latest_schedule; };
  auto& first = h.positioning(kEndless);
  h.formation(kEndless, {"--round-period-ms", "300"});
  for (int id = 0; id <= 9; ++id) h.drone(kEndless, id);
  ASSERT_TRUE(w.pump_until([&] { return latest() >= 4; }, 30s)) << h.read("swarm-formation");

  h.sigkill(first.pid());
  // Rounds time out without positioning (5 s each): restart within one of them.
  std::this_thread::sleep_for(1s);
  clean_shared_memory();
  const int at_restart = latest();
  h.start("swarm-positioning-2", {"swarm-positioning", "--scenario", kScenarios + kEndless});
  // Within two rounds of the one under way at the restart, every non-reference drone is located.
  const auto located_after = [&] {
    std::lock_guard lock(log.mutex);
    for (const auto& [round, n] : log.located)
      if (round > at_restart - 1 && round <= at_restart + 2 && n >= 7) return true;
    return false;
  };
  EXPECT_TRUE(w.pump_until(located_after, 30s)) << "restarted at round " << at_restart << "\n" << h.read("swarm-positioning-2");
  ASSERT_TRUE(w.pump_until([&] { return latest() >= at_restart + 3; }, 30s)) << h.read("swarm-formation");
  h.stop_all();
  const std::string second = h.read("swarm-positioning-2");
  EXPECT_NE(second.find("event=joined round="), std::string::npos) << second;
  EXPECT_GT(h.field("swarm-positioning-2", "stop", "rounds"), 2) << second;
  // Replayed history is recognised, not rejected (it was: future_round for ever).
  EXPECT_EQ(h.field("swarm-positioning-2", "stop", "rejected"), 0) << second;
  EXPECT_GT(h.field("swarm-positioning-2", "stop", "history_samples"), 0) << second;
}

// Killed, then started again with the same --state-file: it continues at the next round (it
// segfaulted 3 s after start, or began again at round 1, which everyone ignored).
TEST(Fault, FormationKilledAndRestartedContinuesFromItsStateFile) {
  Harness h;
  Watcher w(h.domain(), formation_of(kEndless));
  const std::string state = (std::filesystem::temp_directory_path() / ("swarm-state-" + std::to_string(::getpid()) + ".json")).string();
  std::filesystem::remove(state);
  EstimateLog log;
  w.participant().reader(dds::kEmitterSchedule, [&](const msg::EmitterSchedule& s, const auto&) {
    std::lock_guard lock(log.mutex);
    log.latest_schedule = std::max(log.latest_schedule, static_cast<int>(s.round()));
  });
  w.participant().reader(dds::kPositionEstimate, [&](const msg::PositionEstimate& e, const auto&) {
    std::lock_guard lock(log.mutex);
    if (e.status() == msg::ESTIMATE_OK) ++log.located[static_cast<int>(e.round())];
  });
  auto latest = [&] { std::lock_guard lock(log.mutex); return log.latest_schedule; };
  h.positioning(kEndless);
  const std::vector<std::string> args{"swarm-formation", "--scenario", kScenarios + kEndless, "--round-period-ms", "300", "--state-file", state};
  auto& first = h.start("swarm-formation", args);
  for (int id = 0; id <= 9; ++id) h.drone(kEndless, id);
  ASSERT_TRUE(w.pump_until([&] { return latest() >= 4; }, 30s)) << h.read("swarm-formation");
  h.sigkill(first.pid());
  const int at_kill = latest();
  clean_shared_memory();
  ASSERT_TRUE(std::filesystem::exists(state));
  h.start("swarm-formation-2", args);
  // The next schedules continue the numbering and the drones take part: estimates with fixes.
  const auto continued = [&] {
    std::lock_guard lock(log.mutex);
    const auto it = log.located.upper_bound(at_kill);
    return it != log.located.end() && it->first <= at_kill + 2 && it->second >= 7;
  };
  EXPECT_TRUE(w.pump_until(continued, 30s)) << "killed after round " << at_kill << "\n" << h.read("swarm-formation-2");
  h.stop_all();
  const std::string second = h.read("swarm-formation-2");
  EXPECT_NE(second.find("event=resumed source=state_file"), std::string::npos) << second;
  EXPECT_EQ(second.find("event=round round=1 "), std::string::npos) << "started again at round 1:\n" << second;
  std::filesystem::remove(state);
}

// No state file: the restarted formation continues after the newest round in positioning's
// estimate history.
TEST(Fault, FormationRestartedWithoutStateFileContinuesFromTheEstimateHistory) {
  Harness h;
  Watcher w(h.domain(), formation_of(kEndless));
  EstimateLog log;
  w.participant().reader(dds::kEmitterSchedule, [&](const msg::EmitterSchedule& s, const auto&) {
    std::lock_guard lock(log.mutex);
    log.latest_schedule = std::max(log.latest_schedule, static_cast<int>(s.round()));
  });
  w.participant().reader(dds::kPositionEstimate, [&](const msg::PositionEstimate& e, const auto&) {
    std::lock_guard lock(log.mutex);
    if (e.status() == msg::ESTIMATE_OK) ++log.located[static_cast<int>(e.round())];
  });
  auto latest = [&] { std::lock_guard lock(log.mutex); return log.latest_schedule; };
  h.positioning(kEndless);
  auto& first = h.formation(kEndless, {"--round-period-ms", "300"});
  for (int id = 0; id <= 9; ++id) h.drone(kEndless, id);
  ASSERT_TRUE(w.pump_until([&] { return latest() >= 4; }, 30s)) << h.read("swarm-formation");
  h.sigkill(first.pid());
  const int at_kill = latest();
  clean_shared_memory();
  h.start("swarm-formation-2", {"swarm-formation", "--scenario", kScenarios + kEndless, "--round-period-ms", "300"});
  const auto continued = [&] {
    std::lock_guard lock(log.mutex);
    const auto it = log.located.upper_bound(at_kill);
    return it != log.located.end() && it->first <= at_kill + 3 && it->second >= 7;
  };
  EXPECT_TRUE(w.pump_until(continued, 30s)) << "killed after round " << at_kill << "\n" << h.read("swarm-formation-2");
  h.stop_all();
  const std::string second = h.read("swarm-formation-2");
  EXPECT_NE(second.find("event=resumed source=estimate_history"), std::string::npos) << second;
}

}  // namespace
}  // namespace swarm::test
