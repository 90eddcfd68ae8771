// The flying mission as processes: swarm-formation's control loop on its mission clock, the drones
// flying control steps, positioning locating every round; scored by swarmctl run from the truth.
#include "mission_harness.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>

#include <regex>

namespace swarm::test {
namespace {

using namespace std::chrono_literals;

// The leg rows of `swarmctl run|simulate --json`, then the summary.
std::vector<nlohmann::json> legs_of(const std::vector<nlohmann::json>& lines) {
  std::vector<nlohmann::json> out;
  for (const auto& l : lines)
    if (l.contains("leg")) out.push_back(l);
  return out;
}

TEST(DdsFlight, FlownOverDdsEqualsSimulateLegByLegWithTheScenariosNoise) {
  // Every drone draws its sensor and IMU noise from its own stream, in its own process as offline,
  // and the control loop is one class: the same seed gives the same flight, noise included.
  Harness h;
  const std::string sc = "flight-pid.textproto";
  const std::string run_out = h.log("run-stdout"), sim_out = h.log("simulate-stdout");
  auto& run = h.start("swarmctl-run", {"swarmctl", "run", kScenarios + sc, "--json", "--time-scale", "40", "--domain", std::to_string(h.domain()),
                                       "--log-dir", std::filesystem::path(h.log("x")).parent_path().string()},
                      run_out);
  ASSERT_EQ(Harness::wait_exit(run, 110s), std::optional<int>(0)) << h.read("swarmctl-run") << h.read("swarm-formation");
  auto& simulate = h.start("swarmctl-simulate", {"swarmctl", "simulate", kScenarios + sc, "--json"}, sim_out);
  ASSERT_EQ(Harness::wait_exit(simulate, 30s), std::optional<int>(0));
  const auto dds = json_lines(run_out), offline = json_lines(sim_out);
  const auto dds_legs = legs_of(dds), offline_legs = legs_of(offline);
  // Every true pose reached the scorer (else a step is scored over fewer drones: not the flight's figure).
  ASSERT_EQ(dds.back()["summary"]["poses_missing"].get<int>(), 0) << h.read("swarmctl-run");
  ASSERT_EQ(dds_legs.size(), 5u);
  ASSERT_EQ(offline_legs.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(dds_legs[k]["pid_peak_rms_m"].get<double>(), offline_legs[k]["pid_peak_rms_m"].get<double>(), 1e-6) << "leg " << k + 1;
    EXPECT_EQ(dds_legs[k]["pid_settle_s"], offline_legs[k]["pid_settle_s"]) << "leg " << k + 1;
  }
  const auto& d = dds.back()["summary"];
  const auto& o = offline.back()["summary"];
  EXPECT_NEAR(d["rms_pid_m"].get<double>(), o["rms_pid_m"].get<double>(), 1e-6);
  EXPECT_EQ(d["emissions_total"], o["emissions_total"]);
  EXPECT_EQ(d["steps_scored"].get<int>(), 1280) << "every step of the 128 s plan flown and scored";
  EXPECT_TRUE(d["completed"].get<bool>());
  EXPECT_TRUE(d["lost"].empty());
  // (The uncorrected figures of `run` are the offline flight's by design: not compared.)
  // The velocity commands are what the drones flew: the formation's log reports its control loop.
  EXPECT_NE(h.read("swarm-formation").find("event=completed steps=1280 rounds=128"), std::string::npos) << h.read("swarm-formation");
}

TEST(DdsFlight, AKilledFollowerIsLostAndTheOthersKeepFormationThroughTheTurn) {
  // FY03 emits every other round; it is killed at about 20 s of mission time, before the leader's
  // first turn (30 s): the turn is flown with one emitter lost.
  Harness h;
  const std::string sc = "flight-pid.textproto";
  const std::string run_out = h.log("attached-stdout");
  auto& scorer = h.start("swarmctl-run", {"swarmctl", "run", kScenarios + sc, "--attach", "--json", "--domain", std::to_string(h.domain())}, run_out);
  h.positioning(sc);
  auto& formation = h.formation(sc, {"--time-scale", "10"});
  std::map<int, cli::ChildProcess*> drones;
  for (int id = 0; id <= 6; ++id) drones[id] = &h.drone(sc, id);
  Watcher w(h.domain(), control::Formation::hexagon(50));
  ASSERT_TRUE(w.pump_until([&] { return w.last_status() && w.last_status()->round() >= 20; }, 60s)) << h.read("swarm-formation");
  ASSERT_LT(w.last_status()->round(), 30u) << "the kill must come before the turn at 30 s";
  h.sigkill(drones[3]->pid());
  ASSERT_EQ(Harness::wait_exit(formation, 90s), std::optional<int>(0)) << h.read("swarm-formation");
  ASSERT_EQ(Harness::wait_exit(scorer, 20s), std::optional<int>(0)) << h.read("swarmctl-run");
  const auto lines = json_lines(run_out);
  ASSERT_FALSE(lines.empty());
  const auto& summary = lines.back()["summary"];
  EXPECT_EQ(summary["lost"], nlohmann::json::array({3}));
  const auto legs = legs_of(lines);
  ASSERT_EQ(legs.size(), 5u);
  // The remaining five keep formation through both turns and both speed changes, and still beat no
  // correction on every leg (which falls 63 m behind in the turns). Measured: RMS 0.301 m over the
  // flight, peaks of 0.22-0.52 m per leg after the loss (with all six: 0.318 m, peaks 0.28-0.62 m).
  // One follower fewer means two receivers per round instead of three, each fix leaning on emitters
  // it cannot check: the joint filter carries that dependence.
  std::printf("with FY03 lost: RMS %.3f m, leg peaks", summary["rms_pid_m"].get<double>());
  for (const auto& leg : legs) std::printf(" %.3f", leg["pid_peak_rms_m"].get<double>());
  std::printf(" m\n");
  EXPECT_TRUE(summary["pid_beats_none_every_leg"].get<bool>());
  for (std::size_t k = 1; k < legs.size(); ++k)
    EXPECT_LT(legs[k]["pid_peak_rms_m"].get<double>(), 1.0) << "leg " << k + 1;
  EXPECT_LT(summary["rms_pid_m"].get<double>(), 0.6);
  // FY03 is not scheduled once it is lost.
  const std::string log = h.read("swarm-formation");
  const auto lost_at = log.find("event=drone_lost drone=3");
  ASSERT_NE(lost_at, std::string::npos);
  const std::regex emitters(R"(event=round round=(\d+) step=\d+ emitters=([0-9,]+))");
  int after = 0;
  for (auto it = std::sregex_iterator(log.begin() + static_cast<long>(lost_at), log.end(), emitters); it != std::sregex_iterator(); ++it) {
    const std::string list = "," + (*it)[2].str() + ",";
    EXPECT_EQ(list.find(",3,"), std::string::npos) << "round " << (*it)[1];
    ++after;
  }
  EXPECT_GT(after, 90) << "rounds flown after the loss";
}

TEST(DdsFlight, AFollowerWhoseAgentIsRestartedIsTakenBackToItsSlot) {
  // FY03's drone agent is killed (SIGKILL) in the first leg and, once the formation has marked it
  // lost (its 1.5 s lease), started again with its state file, as a supervisor would: a new
  // participant with the airframe where it was. It is taken back, flies the steps it missed with its
  // first command, is scheduled once it reports a step under way and is corrected back to its slot
  // before the first turn (30 s).
  Harness h;
  const std::string sc = "flight-pid.textproto";
  const std::string run_out = h.log("attached-stdout"), state = h.log("drone-3-state");
  auto& scorer = h.start("swarmctl-run", {"swarmctl", "run", kScenarios + sc, "--attach", "--json", "--domain", std::to_string(h.domain())}, run_out);
  h.positioning(sc);
  // At 5 times real time: the formation races through the steps it stalled for (1.5 s of them)
  // while the new agent is matched, so mission time runs on while it comes back.
  auto& formation = h.formation(sc, {"--time-scale", "5"});
  auto drone_3 = [&](const std::string& log) {
    return &h.start(log, {"swarm-drone-sim", "--scenario", kScenarios + sc, "--id", "3", "--state-file", state});
  };
  cli::ChildProcess* three = nullptr;
  for (int id = 0; id <= 6; ++id) {
    if (id == 3) three = drone_3("swarm-drone-3");
    else h.drone(sc, id);
  }
  Watcher w(h.domain(), control::Formation::hexagon(50));
  ASSERT_TRUE(w.pump_until([&] { return w.last_status() && w.last_status()->round() >= 3; }, 60s)) << h.read("swarm-formation");
  ASSERT_LT(w.last_status()->round(), 8u) << "the outage must end well before the turn at 30 s";
  h.sigkill(three->pid());
  ASSERT_TRUE(w.pump_until([&] { return h.read("swarm-formation").find("event=drone_lost drone=3 ") != std::string::npos; }, 10s))
      << h.read("swarm-formation");
  drone_3("swarm-drone-3-2");
  ASSERT_EQ(Harness::wait_exit(formation, 120s), std::optional<int>(0)) << h.read("swarm-formation");
  ASSERT_EQ(Harness::wait_exit(scorer, 20s), std::optional<int>(0)) << h.read("swarmctl-run");
  const std::string log = h.read("swarm-formation"), second = h.read("swarm-drone-3-2");
  EXPECT_NE(second.find("event=resumed source=state_file"), std::string::npos) << second;
  const auto back_at = log.find("event=drone_back drone=3 ");
  ASSERT_NE(back_at, std::string::npos) << log;
  EXPECT_NE(log.find(" back=3 "), std::string::npos) << "the completion line names it\n" << log;
  // Back in the rounds before the turn, and from then on every drone is located in every round;
  // FY03 emits every other round of the fixed schedule again. (Until its agent has flown the steps
  // it missed, the formation races through the steps it stalled for.)
  const std::regex round_line(R"(event=round round=(\d+) step=\d+ emitters=([0-9,]+) estimates=(\d+)/(\d+) )");
  int first_full = 0, emitted = 0, short_after = 0, rounds_after = 0;
  for (auto it = std::sregex_iterator(log.begin() + static_cast<long>(back_at), log.end(), round_line); it != std::sregex_iterator(); ++it) {
    const bool full = (*it)[3] == "7" && (*it)[4] == "7";
    if (!first_full && full) first_full = std::stoi((*it)[1]);
    if (!first_full) continue;
    ++rounds_after;
    if (!full) ++short_after;
    if (("," + (*it)[2].str() + ",").find(",3,") != std::string::npos) ++emitted;
  }
  ASSERT_GT(first_full, 0) << "FY03 never scheduled again\n" << log;
  EXPECT_LT(first_full, 30) << "back in the schedule before the turn\n" << log;
  EXPECT_EQ(short_after, 0) << "every drone's estimate in every round since round " << first_full << "\n" << log;
  EXPECT_GE(emitted, rounds_after / 2 - 1) << "FY03 emits every other round again\n" << log;
  const auto lines = json_lines(run_out);
  ASSERT_FALSE(lines.empty());
  const auto& summary = lines.back()["summary"];
  EXPECT_TRUE(summary["lost"].empty()) << summary.dump();
  EXPECT_EQ(summary["back"], nlohmann::json::array({3})) << summary.dump();
  const auto legs = legs_of(lines);
  ASSERT_EQ(legs.size(), 5u);
  std::printf("FY03 restarted and back: RMS %.3f m, leg peaks", summary["rms_pid_m"].get<double>());
  for (const auto& leg : legs) std::printf(" %.3f", leg["pid_peak_rms_m"].get<double>());
  std::printf(" m\n");
  // With all six flown again the legs after the first are as without the outage (measured over three
  // runs: back at round 12-13, RMS 0.304-0.306 m, peaks of legs 2-5 0.25-0.65 m; unhurt: 0.318 m,
  // 0.28-0.62 m): FY03 is on its slot again, where one follower 2.5 m off would make a leg's RMS 1 m.
  for (std::size_t k = 1; k < legs.size(); ++k)
    EXPECT_LT(legs[k]["pid_peak_rms_m"].get<double>(), 1.0) << "leg " << k + 1;
  EXPECT_TRUE(summary["pid_beats_none_every_leg"].get<bool>());
}

}  // namespace
}  // namespace swarm::test
