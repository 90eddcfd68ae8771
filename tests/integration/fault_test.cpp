// Faults: a service killed with SIGKILL and started again rejoins the running mission.
// The real binaries over the loopback-only profile, one domain per test (mission_harness.hpp).
#include "mission_harness.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/dds/convert.hpp"
#include "swarm/scenario/scenario_file.hpp"

#include <Eigen/Core>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <optional>
#include <regex>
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
  return control::formation_from_spec(s.mission().formation());
}

// latency-10: ten drones, noise, a tolerance it never reaches: rounds go on until they are stopped.
const std::string kEndless = "../bench/scenarios/latency-10.textproto";

// What a supervisor does before restarting a killed service (swarmctl run does it): the dead
// process's shared-memory ports stay behind, and a restarted participant that opens the same port
// receives nothing over it.
void clean_shared_memory() { std::system("fastdds shm clean >/dev/null 2>&1"); }

// What a watcher sees of the mission: the newest schedule, and per round how many drones positioning
// located (status OK). Attached to the watcher's participant; lives as long as it.
class EstimateLog {
 public:
  EstimateLog(Watcher& w, bool estimates) {
    w.participant().reader(dds::kEmitterSchedule, [this](const msg::EmitterSchedule& s, const auto&) {
      std::lock_guard lock(mutex_);
      latest_schedule_ = std::max(latest_schedule_, static_cast<int>(s.round()));
    });
    if (estimates)
      w.participant().reader(dds::kPositionEstimates, [this](const msg::PositionEstimates& b, const auto&) {
        std::lock_guard lock(mutex_);
        for (const auto& e : b.estimates()) {
          if (e.status() != msg::ESTIMATE_OK) continue;
          ++located_[static_cast<int>(e.round())];
          positions_[{static_cast<int>(e.drone()), static_cast<int>(e.round())}] = {e.position().x(), e.position().y()};
        }
      });
  }
  // Drones that took part (emitted or measured) in a round, as they announce and measure.
  void watch_participation(Watcher& w) {
    w.participant().reader(dds::kEmitterAnnouncement, [this](const msg::EmitterAnnouncement& a, const auto&) {
      std::lock_guard lock(mutex_);
      ++took_part_[{a.emitter(), static_cast<int>(a.round())}];
    });
    w.participant().reader(dds::kBearingMeasurement, [this](const msg::BearingMeasurement& m, const auto&) {
      std::lock_guard lock(mutex_);
      if (m.round() > 0) ++took_part_[{m.receiver(), static_cast<int>(m.round())}];
    });
  }
  bool took_part(int drone, int from, int to) {
    std::lock_guard lock(mutex_);
    for (int round = from; round <= to; ++round)
      if (took_part_.count({drone, round})) return true;
    return false;
  }
  // Rounds in which `drone` emitted or measured more than once (a sample per round per drone).
  std::vector<int> twice(int drone) {
    std::lock_guard lock(mutex_);
    std::vector<int> out;
    for (const auto& [key, n] : took_part_)
      if (key.first == drone && n > 1) out.push_back(key.second);
    return out;
  }
  // Where positioning located `drone` in `round`, if it did.
  std::optional<Eigen::Vector2d> position(int drone, int round) {
    std::lock_guard lock(mutex_);
    const auto it = positions_.find({drone, round});
    return it == positions_.end() ? std::nullopt : std::optional(it->second);
  }
  int latest() {
    std::lock_guard lock(mutex_);
    return latest_schedule_;
  }
  // Some round in [from, to] had at least `drones` located.
  bool located(int from, int to, int drones) {
    std::lock_guard lock(mutex_);
    for (int round = from; round <= to; ++round)
      if (located_.count(round) && located_.at(round) >= drones) return true;
    return false;
  }

 private:
  std::mutex mutex_;
  std::map<int, int> located_;
  std::map<std::pair<int, int>, Eigen::Vector2d> positions_;  // (drone, round)
  std::map<std::pair<int, int>, int> took_part_;              // (drone, round) → samples
  int latest_schedule_ = 0;
};

// One drone's simulated truth as it arrives: every pose it publishes (after each move, and at the
// start of its process), in order.
class TruthTrail {
 public:
  struct Pose {
    int round = 0;
    Eigen::Vector2d position;
  };
  TruthTrail(Watcher& w, int drone) {
    w.participant().reader(dds::kGroundTruth, [this, drone](const msg::GroundTruth& g, const auto&) {
      if (static_cast<int>(g.drone()) != drone || g.emitting()) return;
      std::lock_guard lock(mutex_);
      poses_.push_back({static_cast<int>(g.round()), {g.x(), g.y()}});
    });
  }
  std::vector<Pose> poses() {
    std::lock_guard lock(mutex_);
    return poses_;
  }

 private:
  std::mutex mutex_;
  std::vector<Pose> poses_;
};

TEST(Fault, PositioningKilledAndRestartedRejoinsWithinTwoRounds) {
  Harness h;
  Watcher w(h.domain(), formation_of(kEndless));
  EstimateLog log(w, false);
  auto latest = [&] { return log.latest(); };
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
  ASSERT_TRUE(w.pump_until([&] { return latest() >= at_restart + 3; }, 30s)) << h.read("swarm-formation");
  h.stop_all();
  const std::string second = h.read("swarm-positioning-2");
  // Within two rounds of the one under way at the restart, the restarted service locates every
  // drone that is not a reference and the formation holds every estimate (read from their logs:
  // an observer's reader, new to the restarted writer, may miss its first samples).
  bool located = false;
  for (int round = at_restart; round <= at_restart + 2 && !located; ++round)
    located = second.find(fmt::format("event=round round={} measurements=6 fixes=8 ", round)) != std::string::npos;
  EXPECT_TRUE(located) << "restarted at round " << at_restart << "\n" << second;
  const std::string formation_log = h.read("swarm-formation");
  int full = 0;
  for (int round = at_restart; round <= at_restart + 2; ++round) {
    const auto at = formation_log.find(fmt::format("event=round round={} ", round));
    if (at != std::string::npos && formation_log.compare(formation_log.find("estimates=", at), 16, "estimates=10/10 ") == 0) ++full;
  }
  EXPECT_GE(full, 2) << "the formation got every estimate of the rounds after the restart\n" << formation_log;
  EXPECT_NE(second.find("event=joined round="), std::string::npos) << second;
  EXPECT_GT(h.field("swarm-positioning-2", "stop", "rounds"), 2) << second;
  // Replayed history is recognised, not rejected (it was: future_round for ever).
  EXPECT_EQ(h.field("swarm-positioning-2", "stop", "rejected"), 0) << second;
  EXPECT_GT(h.field("swarm-positioning-2", "stop", "history_samples"), 0) << second;
  // A positioning restarted is no stuck link: no drone made a new participant for it.
  for (int id = 0; id <= 9; ++id)
    EXPECT_EQ(h.read("swarm-drone-" + std::to_string(id)).find("event=link_stuck"), std::string::npos) << "drone " << id;
}

// Killed, then started again with the same --state-file: it continues at the next round (a new
// round 1 would be ignored by everyone).
TEST(Fault, FormationKilledAndRestartedContinuesFromItsStateFile) {
  Harness h;
  Watcher w(h.domain(), formation_of(kEndless));
  const std::string state = (std::filesystem::temp_directory_path() / ("swarm-state-" + std::to_string(::getpid()) + ".json")).string();
  std::filesystem::remove(state);
  EstimateLog log(w, true);
  auto latest = [&] { return log.latest(); };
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
  const auto continued = [&] { return log.located(at_kill + 1, at_kill + 2, 7); };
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
  EstimateLog log(w, true);
  auto latest = [&] { return log.latest(); };
  h.positioning(kEndless);
  auto& first = h.formation(kEndless, {"--round-period-ms", "300"});
  for (int id = 0; id <= 9; ++id) h.drone(kEndless, id);
  ASSERT_TRUE(w.pump_until([&] { return latest() >= 4; }, 30s)) << h.read("swarm-formation");
  h.sigkill(first.pid());
  const int at_kill = latest();
  clean_shared_memory();
  h.start("swarm-formation-2", {"swarm-formation", "--scenario", kScenarios + kEndless, "--round-period-ms", "300"});
  const auto continued = [&] { return log.located(at_kill + 1, at_kill + 3, 7); };  // one round number is skipped
  EXPECT_TRUE(w.pump_until(continued, 30s)) << "killed after round " << at_kill << "\n" << h.read("swarm-formation-2");
  h.stop_all();
  const std::string second = h.read("swarm-formation-2");
  const auto resumed = second.find("event=resumed source=estimate_history round=");
  ASSERT_NE(resumed, std::string::npos) << second;
  // The whole history, not its first samples: it resumes after the newest round the watcher saw
  // located before the kill (positioning's answer to the new muster comes after all of it).
  EXPECT_GE(std::stoi(second.substr(resumed + std::string("event=resumed source=estimate_history round=").size())), at_kill) << second;
}

// Polls `done` every 50 ms until it holds or `limit` has passed; returns whether it held.
bool poll_until(const std::function<bool()>& done, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

// How many times `what` occurs in `text`.
int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The pid of the process whose command line holds every one of `words` (bounded wait).
std::optional<pid_t> find_process(const std::vector<std::string>& words, std::chrono::seconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    for (const auto& e : std::filesystem::directory_iterator("/proc")) {
      const std::string name = e.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::ifstream in(e.path() / "cmdline");
      std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::replace(cmd.begin(), cmd.end(), '\0', ' ');
      if (std::all_of(words.begin(), words.end(), [&](const std::string& w) { return cmd.find(w) != std::string::npos; }))
        return static_cast<pid_t>(std::stoi(name));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return std::nullopt;
}

// The endless mission cut to 14 rounds: it ends (not converged, exit 1) whatever happens.
std::string fourteen_rounds(const Harness& h) {
  std::ifstream in(kScenarios + kEndless);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("max_rounds: 200"), 15, "max_rounds: 14");
  const std::string path = h.log("fourteen") + ".textproto";
  std::ofstream(path) << text;
  return path;
}

// The rounds a formation log reports, each with its "estimates=received/participants".
std::map<int, std::string> reported_rounds(const std::string& log) {
  std::map<int, std::string> rounds;
  const std::regex line(R"(event=round round=(\d+) .*?estimates=(\d+/\d+) )");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator(); ++it)
    rounds[std::stoi((*it)[1])] = (*it)[2];
  return rounds;
}

// Waits (bounded) until `done` holds for the rounds in the formation log swarmctl run writes.
bool until_rounds(const Harness& h, const std::function<bool(const std::map<int, std::string>&)>& done, std::chrono::seconds limit) {
  return poll_until([&] { return done(reported_rounds(h.read("swarm-formation"))); }, limit);
}

// swarmctl run's supervisor: a service killed mid-mission is restarted, the mission goes on to its
// end, and the restart is counted. The kills follow the rounds, not the clock: killed by a timer,
// the formation could die in round 13 of 14, and the round it had scheduled is skipped on resume by
// design (no round number is used twice), which would leave too few rounds after the restart to
// assert on.
TEST(Fault, SwarmctlRunRestartsAKilledServiceAndTheMissionGoesOn) {
  Harness h;
  const std::string sc = fourteen_rounds(h), out = h.log("run-stdout");
  const std::string logs = std::filesystem::path(h.log("x")).parent_path().string();
  auto& run = h.start("swarmctl-run", {"swarmctl", "run", sc, "--json", "--domain", std::to_string(h.domain()), "--round-period-ms", "400",
                                       "--log-dir", logs}, out);
  const auto positioning = find_process({"swarm-positioning", "--domain " + std::to_string(h.domain())}, 20s);
  ASSERT_TRUE(positioning);
  ASSERT_TRUE(until_rounds(h, [](const auto& r) { return r.count(3) > 0; }, 30s)) << h.read("swarm-formation");
  h.sigkill(*positioning);
  const int at_positioning_kill = reported_rounds(h.read("swarm-formation")).rbegin()->first;
  // The restarted positioning has located every drone in a round before the formation is killed.
  ASSERT_TRUE(until_rounds(h, [&](const auto& r) { return r.rbegin()->first > at_positioning_kill && r.rbegin()->second == "10/10"; }, 30s))
      << h.read("swarm-formation") << h.read("swarmctl-run");
  const int at_formation_kill = reported_rounds(h.read("swarm-formation")).rbegin()->first;
  ASSERT_LE(at_formation_kill, 9) << "too few rounds would be left after the formation's restart";
  const auto formation = find_process({"swarm-formation", "--domain " + std::to_string(h.domain())}, 5s);
  ASSERT_TRUE(formation);
  h.sigkill(*formation);
  ASSERT_EQ(Harness::wait_exit(run, 90s), std::optional<int>(1)) << "14 rounds, not converged: exit 1\n" << h.read("swarmctl-run");
  const std::string err = h.read("swarmctl-run");
  EXPECT_NE(err.find("event=died service=swarm-positioning status=137"), std::string::npos) << err;
  EXPECT_NE(err.find("event=restarted service=swarm-positioning"), std::string::npos) << err;
  EXPECT_NE(err.find("event=restarted service=swarm-formation"), std::string::npos) << err;
  // The mission goes on to its last round, located, in the restarted formation's own log. (What
  // swarmctl run's scorer prints is not asserted here: its status reader may receive nothing from
  // the restarted formation.)
  const std::string formation_log = h.read("swarm-formation");
  EXPECT_NE(formation_log.find("event=resumed source=state_file"), std::string::npos) << formation_log;
  const std::map<int, std::string> rounds = reported_rounds(formation_log);
  EXPECT_EQ(rounds.count(14), 1u) << formation_log;
  // At most the round scheduled when the formation died is skipped; none is reported twice.
  EXPECT_GE(rounds.size(), 13u) << formation_log;
  EXPECT_EQ(static_cast<std::size_t>(count_of(formation_log, "event=round round=")), rounds.size()) << "a round reported twice\n" << formation_log;
  for (int round = 12; round <= 14; ++round)
    EXPECT_EQ(rounds.count(round) ? rounds.at(round) : "missing", "10/10")
        << "round " << round << ": the last rounds get every estimate again after the restarts (formation killed after round "
        << at_formation_kill << ")\n" << formation_log;
  const auto resumed = formation_log.find("event=resumed source=state_file");
  if (resumed != std::string::npos) {
    EXPECT_EQ(formation_log.find("event=muster_timeout unheard=", resumed), std::string::npos)
        << "resumed drones do not muster again: the resumed muster names nobody unheard\n" << formation_log;
  }
  std::ifstream in(out);
  std::string line, summary;
  while (std::getline(in, line))
    if (line.find("\"summary\"") != std::string::npos) summary = line;
  EXPECT_NE(summary.find("\"restarts\":2"), std::string::npos) << summary;
}

TEST(Fault, WithRestartNeverAKilledServiceEndsTheMissionWithExit4) {
  Harness h;
  const std::string sc = fourteen_rounds(h);
  auto& run = h.start("swarmctl-run", {"swarmctl", "run", sc, "--domain", std::to_string(h.domain()), "--round-period-ms", "400", "--restart",
                                       "never", "--log-dir", std::filesystem::path(h.log("x")).parent_path().string()},
                      h.log("run-stdout"));
  const auto positioning = find_process({"swarm-positioning", "--domain " + std::to_string(h.domain())}, 20s);
  ASSERT_TRUE(positioning);
  std::this_thread::sleep_for(2s);
  h.sigkill(*positioning);
  EXPECT_EQ(Harness::wait_exit(run, 30s), std::optional<int>(4)) << h.read("swarmctl-run");
  EXPECT_NE(h.read("swarmctl-run").find("event=gave_up service=swarm-positioning"), std::string::npos) << h.read("swarmctl-run");
}

std::vector<std::string> drone_args(int id, const std::string& state_file) {
  std::vector<std::string> a{"swarm-drone-sim", "--scenario", kScenarios + kEndless, "--id", std::to_string(id)};
  if (!state_file.empty()) a.insert(a.end(), {"--state-file", state_file});
  return a;
}

// A drone scheduled by a formation, with positioning discovered, while no reader matches its
// measurements (the stuck pair of Fast DDS 2.9.1's SecurityManager race, docs/operations.md "Faults"; here a
// participant that calls itself positioning and reads nothing) starts again on a new participant,
// from where the last one left it, waiting twice as long each time; once a reader matches, it stays.
TEST(Fault, ADroneWhoseMeasurementsPositioningNeverMatchesStartsAgainOnANewParticipant) {
  Harness h;
  std::mutex mutex;
  std::set<std::string> participants;  // drone 5's, as a peer discovers them
  dds::ParticipantOptions po;
  po.domain = h.domain();
  po.name = "test positioning";
  po.user_data = "swarm-positioning";
  dds::Participant positioning(po, [&](const dds::PeerEvent& e) {
    std::lock_guard lock(mutex);
    if (e.kind == dds::PeerEvent::joined && e.user_data == "swarm-drone ids=5") participants.insert(e.guid);
  });
  auto schedules = positioning.writer(dds::kEmitterSchedule);
  msg::EmitterSchedule muster;  // round 0: the muster (TRANSIENT_LOCAL: a reader that comes later gets it)
  muster.stamp_ns(dds::now_ns());
  schedules.write(muster);
  h.start("swarm-drone-5", {"swarm-drone-sim", "--scenario", kScenarios + kEndless, "--id", "5", "--unmatched-timeout-ms", "500"});
  auto count = [&](const std::string& what) { return count_of(h.read("swarm-drone-5"), what); };
  const auto since = std::chrono::steady_clock::now();
  // Each renewal is logged as stuck, then as resumed on the new participant (milliseconds later).
  ASSERT_TRUE(poll_until([&] { return count("event=link_stuck drones=5 ") >= 3 && count("event=resumed source=new_participant drones=5 ") >= 3; }, 20s))
      << h.read("swarm-drone-5");
  // After 0.5, 1 and 2 s: waiting twice as long each time, not a storm of participants.
  EXPECT_GE(std::chrono::steady_clock::now() - since, 3500ms) << h.read("swarm-drone-5");
  EXPECT_EQ(count("event=link_stuck drones=5 "), 3) << h.read("swarm-drone-5");
  positioning.reader(dds::kBearingMeasurement, [](const msg::BearingMeasurement&, const auto&) {});
  std::this_thread::sleep_for(5s);  // more than the 4 s the fourth participant would wait
  EXPECT_EQ(count("event=link_stuck drones=5 "), 3) << "matched now: no more renewals\n" << h.read("swarm-drone-5");
  h.stop_all();
  EXPECT_EQ(count("event=stop "), 1) << "stopped cleanly, once\n" << h.read("swarm-drone-5");
  std::lock_guard lock(mutex);
  EXPECT_EQ(participants.size(), 4u) << "each start is a participant of its own, discovered anew";
}

// The endless mission with ten drones, drone 5 keeping `state`; drone 5 killed (SIGKILL) once round
// `round` is scheduled, and a second for its last samples to arrive. Returns the round then under
// way, or -1 when the mission never got there (a failure is recorded).
int run_then_kill_drone_5(Harness& h, Watcher& w, EstimateLog& log, const std::string& state, int round) {
  h.positioning(kEndless);
  h.formation(kEndless, {"--round-period-ms", "300"});
  cli::ChildProcess* five = nullptr;
  for (int id = 0; id <= 9; ++id) {
    auto& p = h.start("swarm-drone-" + std::to_string(id), drone_args(id, id == 5 ? state : ""));
    if (id == 5) five = &p;
  }
  if (!w.pump_until([&] { return log.latest() >= round; }, 30s)) {
    ADD_FAILURE() << "round " << round << " never came\n" << h.read("swarm-formation");
    return -1;
  }
  h.sigkill(five->pid());
  w.pump_until([] { return false; }, 1s);
  return log.latest();
}

// A drone agent killed and started again with its state file goes on where it was: its simulated
// airframe is where it was (not back at its initial pose), no round is taken part in twice, and
// positioning locates it again within two rounds.
TEST(Fault, DroneKilledAndRestartedGoesOnFromItsStateFile) {
  Harness h;
  Watcher w(h.domain(), formation_of(kEndless));
  EstimateLog log(w, true);
  log.watch_participation(w);
  TruthTrail trail(w, 5);
  const std::string state = h.log("drone-5-state");
  const int at_kill = run_then_kill_drone_5(h, w, log, state, 4);
  ASSERT_GE(at_kill, 0);
  const std::vector<TruthTrail::Pose> before = trail.poses();
  ASSERT_FALSE(before.empty());
  // Killed between a save's two steps, the state is the complete PATH.tmp (state_file_io.hpp).
  ASSERT_TRUE(std::filesystem::exists(state) || std::filesystem::exists(state + ".tmp"));
  clean_shared_memory();
  h.start("swarm-drone-5-2", drone_args(5, state));
  // It takes part again in one of the two rounds after the one under way (it emits in most rounds
  // of this mission: emitters are not located, so taking part is what is asserted).
  EXPECT_TRUE(w.pump_until([&] { return log.took_part(5, at_kill + 1, at_kill + 2); }, 30s))
      << "drone 5 took part within two rounds of round " << at_kill << "\n" << h.read("swarm-drone-5-2");
  h.stop_all();
  const std::string second = h.read("swarm-drone-5-2");
  EXPECT_NE(second.find("event=resumed source=state_file"), std::string::npos) << second;
  // The first pose of the new process is the last of the old one, to the bit (JSON round trip).
  const std::vector<TruthTrail::Pose> all = trail.poses();
  ASSERT_GT(all.size(), before.size()) << "the restarted drone published no pose";
  EXPECT_EQ(all[before.size()].position, before.back().position) << "moved from (" << before.back().position.transpose() << ") to ("
                                                                 << all[before.size()].position.transpose() << ") by restarting";
  EXPECT_EQ(h.field("swarm-drone-5-2", "stop", "state_write_failures"), 0) << second;
  EXPECT_TRUE(log.twice(5).empty()) << "drone 5 took part twice in round " << (log.twice(5).empty() ? 0 : log.twice(5).front());
}

// A drone whose odometry starts again from zero while the airframe stays where it is (an autopilot
// rebooted: the drone agent restarts with a state file that keeps the pose but not the odometry).
// Positioning sees the drone's samples come from a new writer and drops the drone's earlier rounds
// from its window instead of offsetting them by a wrong odometry, and locates it where it is.
TEST(Fault, DroneWhoseOdometryStartsAgainIsLocatedWhereItIsNotWhereItsOldOdometrySays) {
  Harness h;
  Watcher w(h.domain(), formation_of(kEndless));
  EstimateLog log(w, true);
  TruthTrail trail(w, 5);
  auto latest = [&] { return log.latest(); };
  const std::string state = h.log("drone-5-state");
  const int at_kill = run_then_kill_drone_5(h, w, log, state, 6);
  ASSERT_GE(at_kill, 0);
  // The pose stays, the odometry goes.
  nlohmann::json saved;
  std::ifstream(state) >> saved;
  auto& airframe = saved["drones"][0]["airframe"];
  const double odometry = std::hypot(airframe.at("odometry_x").get<double>(), airframe.at("odometry_y").get<double>());
  airframe.erase("odometry_x");
  airframe.erase("odometry_y");
  std::ofstream(state) << saved.dump();
  clean_shared_memory();
  h.start("swarm-drone-5-2", drone_args(5, state));
  ASSERT_TRUE(w.pump_until([&] { return latest() >= at_kill + 7; }, 30s)) << h.read("swarm-formation");
  h.stop_all();
  EXPECT_GE(h.field("swarm-positioning", "stop", "odometry_resets"), 1) << h.read("swarm-positioning");
  // Each of the six rounds after the restart in which drone 5 was located (it emits in most rounds
  // of this mission; an emitter's estimate comes only from the joint solve): its estimate against
  // where it was when it measured (its newest pose of an earlier round).
  const std::vector<TruthTrail::Pose> all = trail.poses();
  int checked = 0;
  double worst = 0.0;
  for (int round = at_kill + 1; round <= at_kill + 6; ++round) {
    const auto estimate = log.position(5, round);
    if (!estimate) continue;
    std::optional<Eigen::Vector2d> truth;
    for (const auto& p : all)
      if (p.round < round) truth = p.position;
    if (!truth) continue;
    worst = std::max(worst, (*estimate - *truth).norm());
    ++checked;
  }
  std::cout << "drone 5 after its odometry reset: " << checked << " rounds located, worst " << worst << " m off; its old odometry was " << odometry
            << " m\n";
  EXPECT_GE(checked, 2) << "drone 5 located in at least two of the six rounds after its restart";
  EXPECT_LT(worst, 1.0) << "metres off its true position after the restart (its old odometry was " << odometry << " m)";
  // On failure, the logs that say which drone was missing and why.
  if (::testing::Test::HasFailure())
    std::cout << "formation:\n" << h.read("swarm-formation") << "\ndrone 5:\n" << h.read("swarm-drone-5") << "\ndrone 5 restarted:\n"
              << h.read("swarm-drone-5-2");
}

}  // namespace
}  // namespace swarm::test
