// The DDS mission end to end: real processes (swarm-drone ×N, swarm-positioning, swarm-formation,
// swarmctl run) on the loopback-only profile, each test on its own domain.
#include "mission_harness.hpp"
#include "png_pixels.hpp"
#include "recorded_mission.hpp"
#include "mcap_tools.hpp"
#include "recording_file.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/dds/convert.hpp"
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/sim/integrity_tally.hpp"
#include "swarm/sim/mission.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/statistics/topic_names.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iterator>
#include <mutex>
#include <regex>
#include <set>

namespace swarm::test {
namespace {

using namespace std::chrono_literals;

scenario::Scenario load(const std::string& name) {
  scenario::Scenario s;
  const auto e = scenario::load_scenario(kScenarios + name, s);
  EXPECT_FALSE(e.has_value()) << (e ? e->what() : "");
  return s;
}

control::Formation formation_of(const std::string& name) { return control::formation_from_spec(load(name).mission().formation()); }

// positioning, formation (with `formation_args`) and the ten drones of `scenario` except `skip`.
cli::ChildProcess& start_mission(Harness& h, const std::string& scenario, std::vector<std::string> formation_args, int skip = -1) {
  h.positioning(scenario);
  auto& formation = h.formation(scenario, std::move(formation_args));
  for (int id = 0; id <= 9; ++id)
    if (id != skip) h.drone(scenario, id);
  return formation;
}

// swarmctl run --json as a child process (expected to exit with `rc`); its round lines, parsed.
std::vector<nlohmann::json> run_json(Harness& h, const std::string& scenario, int rc_expected = 0, const std::vector<std::string>& extra = {}) {
  const std::string out = h.log("swarmctl-run-stdout");
  std::vector<std::string> argv{"swarmctl", "run", kScenarios + scenario, "--json", "--domain", std::to_string(h.domain()), "--log-dir",
                                std::filesystem::path(h.log("x")).parent_path().string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  auto& run = h.start("swarmctl-run", argv, out);
  const auto rc = Harness::wait_exit(run, 90s);
  EXPECT_EQ(rc, std::optional<int>(rc_expected)) << h.read("swarmctl-run");
  return json_lines(out);
}

void expect_same_as_simulate(const std::string& scenario, const std::vector<nlohmann::json>& dds) {
  const sim::MissionResult offline = sim::run_adjustment_mission(load(scenario));
  ASSERT_EQ(dds.size(), offline.rounds.size() + 1) << "one line per round plus the summary";
  for (std::size_t k = 0; k < offline.rounds.size(); ++k) {
    const sim::RoundRecord& r = offline.rounds[k];
    EXPECT_EQ(dds[k]["round"].get<int>(), r.round);
    EXPECT_EQ(dds[k]["emitters"].get<std::vector<int>>(), r.emitters) << "round " << r.round;
    EXPECT_NEAR(dds[k]["max_slot_error_m"].get<double>(), r.score.max_slot_error_m, 1e-9) << "round " << r.round;
    EXPECT_NEAR(dds[k]["rms_slot_error_m"].get<double>(), r.score.rms_slot_error_m, 1e-9) << "round " << r.round;
    EXPECT_EQ(dds[k]["emissions_total"].get<int>(), r.emissions_total);
  }
  EXPECT_TRUE(dds.back()["summary"]["converged"].get<bool>());
  EXPECT_TRUE(offline.converged);
}

TEST(DdsMission, CumcmQ13OverDdsMatchesSimulateRoundByRound) {
  Harness h;
  const auto lines = run_json(h, "cumcm-q1-3.textproto");
  expect_same_as_simulate("cumcm-q1-3.textproto", lines);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back()["summary"]["processes"].get<int>(), 12) << "10 drone processes and the two services";
}

// Noise and gross errors over DDS: every drone process draws its sensor's noise (and multipath) from
// its own stream, as the offline mission does, so `run` must give simulate's rounds, the same
// measurements gated out as outliers, and the same final error.
TEST(DdsMission, OutlierScenarioOverDdsMatchesSimulateRoundByRound) {
  Harness h;
  // 12 rounds under noise do not reach the 1e-6 m tolerance: not converged, exit 1.
  const auto dds = run_json(h, "cumcm-q1-3-outliers.textproto", 1);
  const sim::MissionResult offline = sim::run_adjustment_mission(load("cumcm-q1-3-outliers.textproto"));
  ASSERT_EQ(dds.size(), offline.rounds.size() + 1) << "one line per round plus the summary";
  int outliers = 0;
  const positioning::IntegrityParams params = control::integrity_params(load("cumcm-q1-3-outliers.textproto").mission());
  sim::IntegrityTally total;
  for (std::size_t k = 0; k < offline.rounds.size(); ++k) {
    const sim::RoundRecord& r = offline.rounds[k];
    EXPECT_EQ(dds[k]["emitters"].get<std::vector<int>>(), r.emitters) << "round " << r.round;
    EXPECT_NEAR(dds[k]["max_slot_error_m"].get<double>(), r.score.max_slot_error_m, 1e-9) << "round " << r.round;
    EXPECT_EQ(dds[k]["outliers"].get<int>(), r.outliers) << "round " << r.round;
    outliers += r.outliers;
    // Every estimate's level and state travel in the formation's status; the scorer finds the
    // same Stanford counts as simulate.
    if (r.emitters.empty()) continue;
    sim::IntegrityTally t;
    t.add(r, 0.0);
    total.add(r, params.alert_limit_m);
    ASSERT_TRUE(dds[k].contains("integrity")) << "round " << r.round;
    EXPECT_EQ(dds[k]["integrity"]["estimates"].get<long>(), t.estimates) << "round " << r.round;
    EXPECT_EQ(dds[k]["integrity"]["unavailable"].get<long>(), t.unavailable) << "round " << r.round;
    EXPECT_EQ(dds[k]["integrity"]["alerts"].get<long>(), t.alerts) << "round " << r.round;
    EXPECT_EQ(dds[k]["integrity"]["misleading"].get<long>(), t.misleading) << "round " << r.round;
    EXPECT_EQ(dds[k].value("reacquired", std::vector<int>{}), r.reacquired) << "round " << r.round;
  }
  EXPECT_GT(outliers, 5) << "5 % of 36 angles a round are off by up to 10°";
  EXPECT_GT(total.unavailable, 0) << "the first round's levels exceed the alert limit";
  EXPECT_LT(offline.rounds.back().score.max_slot_error_m, 0.3);
  const auto& summary = dds.back()["summary"]["integrity"];
  EXPECT_EQ(summary["estimates"].get<long>(), total.estimates);
  EXPECT_EQ(summary["misleading"].get<long>(), total.misleading);
}

// Station keeping over DDS: the simulated drones drift in every round period (told of a silent one
// by its hold), positioning adds the drift between rounds, the formation stays silent while the
// predicted errors allow: the same periods, rounds, emitters and errors as simulate. (Periods 100 ms
// apart instead of the scenario's 10 s: the status topic keeps only the latest, and the scorer must
// see every period's.)
TEST(DdsMission, KeepingStationAgainstDriftOverDdsMatchesSimulatePeriodByPeriod) {
  Harness h;
  const auto dds = run_json(h, "cumcm-q1-3-station.textproto", 0, {"--round-period-ms", "100"});
  const sim::MissionResult offline = sim::run_adjustment_mission(load("cumcm-q1-3-station.textproto"));
  ASSERT_EQ(dds.size(), offline.rounds.size() + 1) << "one line per round period plus the summary";
  int silent = 0;
  for (std::size_t k = 0; k < offline.rounds.size(); ++k) {
    const sim::RoundRecord& r = offline.rounds[k];
    EXPECT_EQ(dds[k]["round"].get<int>(), r.round);
    EXPECT_EQ(dds[k]["emitters"].get<std::vector<int>>(), r.emitters) << "round " << r.round;
    EXPECT_NEAR(dds[k]["max_slot_error_m"].get<double>(), r.score.max_slot_error_m, 1e-9) << "round " << r.round;
    EXPECT_EQ(dds[k]["emissions_total"].get<int>(), r.emissions_total) << "round " << r.round;
    silent += k > 0 && r.emitters.empty() ? 1 : 0;
  }
  EXPECT_GT(silent, 20) << "most of the 40 watched periods are silent";
  EXPECT_TRUE(dds.back()["summary"]["converged"].get<bool>());
}

TEST(DdsMission, ConeOverDdsMatchesSimulateRoundByRound) {
  Harness h;
  expect_same_as_simulate("cumcm-q2-cone.textproto", run_json(h, "cumcm-q2-cone.textproto"));
}

TEST(DdsMission, DroneStartedLateJoinsTheRunningMission) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto";
  Watcher w(h.domain(), formation_of(sc));
  auto& formation = start_mission(h, sc, {"--start-timeout-ms", "1500", "--round-period-ms", "200"}, /*skip=*/5);
  // The mission starts without FY05 and runs at least one round.
  ASSERT_TRUE(w.pump_until([&] { return w.last_status() && w.last_status()->round() >= 1; }, 20s)) << h.read("swarm-formation");
  const auto before = *w.last_status();
  EXPECT_EQ(before.drones()[5].state(), msg::DRONE_ABSENT);
  h.drone(sc, 5);
  ASSERT_EQ(Harness::wait_exit(formation, 40s), std::optional<int>(0)) << h.read("swarm-formation");
  ASSERT_TRUE(w.pump_until([&] { return w.observer().last_phase() == msg::PHASE_CONVERGED; }, 10s));
  const auto& last = *w.last_status();
  EXPECT_EQ(last.phase(), msg::PHASE_CONVERGED);
  EXPECT_EQ(last.drones()[5].state(), msg::DRONE_OK) << "FY05 located and commanded";
  EXPECT_NE(h.read("swarm-formation").find("event=drone_added drone=5"), std::string::npos);
  // The truth agrees: FY05 flew to its slot with everyone else.
  ASSERT_FALSE(w.rounds().empty());
  EXPECT_LT(w.rounds().back().score.max_slot_error_m, 1e-6);
  EXPECT_TRUE(w.rounds().back().positions.count(5));
}

TEST(DdsMission, KilledDroneIsMarkedLostAndTheOthersConverge) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto";
  Watcher w(h.domain(), formation_of(sc));
  h.positioning(sc);
  auto& formation = h.formation(sc, {"--round-period-ms", "700"});
  std::map<int, cli::ChildProcess*> drones;
  for (int id = 0; id <= 9; ++id) drones[id] = &h.drone(sc, id);
  ASSERT_TRUE(w.pump_until([&] { return w.last_status() && w.last_status()->round() >= 1; }, 20s)) << h.read("swarm-formation");
  ASSERT_EQ(w.last_status()->round(), 1u) << "the test kills FY06 mid-mission, before round 2 ends";
  h.sigkill(drones[6]->pid());
  ASSERT_EQ(Harness::wait_exit(formation, 40s), std::optional<int>(0)) << h.read("swarm-formation");
  ASSERT_TRUE(w.pump_until([&] { return w.observer().last_phase() == msg::PHASE_CONVERGED; }, 10s));
  const auto& last = *w.last_status();
  EXPECT_EQ(last.drones()[6].state(), msg::DRONE_LOST);
  for (const auto& d : last.drones()) {
    if (d.drone() != 6) {
      EXPECT_EQ(d.state(), msg::DRONE_OK) << "FY" << d.drone();
    }
  }
  EXPECT_NE(h.read("swarm-formation").find("event=drone_lost drone=6"), std::string::npos);
  // Every surviving drone is on its slot (truth), FY06 stayed where it died.
  auto positions = w.rounds().back().positions;
  positions.erase(6);
  EXPECT_LT(sim::score(formation_of(sc), positions).max_slot_error_m, 1e-6);
  std::system("fastdds shm clean >/dev/null 2>&1");  // the killed process could not remove its segments
}

TEST(DdsMission, MalformedMeasurementsAreRejectedAndCountedWhileTheMissionConverges) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto";
  Watcher w(h.domain(), formation_of(sc));
  auto bad = w.participant().writer(dds::kBearingMeasurement);
  std::optional<int> round;
  w.participant().reader(dds::kEmitterSchedule, [&](const msg::EmitterSchedule& s, const auto&) {
    w.loop().post([&, r = static_cast<int>(s.round())] { round = r; });
  });
  auto& formation = start_mission(h, sc, {"--round-period-ms", "300"});
  ASSERT_TRUE(w.pump_until([&] { return round && *round >= 2; }, 20s)) << h.read("swarm-formation");
  auto sample = [&](int receiver, int r, double rad) {
    msg::BearingMeasurement m;
    m.receiver(receiver);
    m.round(static_cast<std::uint32_t>(r));
    msg::SignalPairAngle a;
    a.signal_a(1);
    a.signal_b(2);
    a.rad(rad);
    m.angles().push_back(a);
    m.stamp_ns(dds::now_ns());
    return m;
  };
  // For the next round (the current one may be estimated by the time they arrive: they would all be
  // stale), and one for round 1, which positioning estimated before round 2 was scheduled.
  const int next = *round + 1;
  bad.write(sample(3, next, std::nan("")));  // NaN
  bad.write(sample(99, next, 1.0));          // not in the formation
  bad.write(sample(4, 1, 1.0));              // round 1 is already estimated
  bad.write(sample(5, next, 4.0));           // pair angle outside (0, π)
  ASSERT_EQ(Harness::wait_exit(formation, 40s), std::optional<int>(0)) << h.read("swarm-formation");
  h.stop_all();  // positioning writes its counters on the way out
  EXPECT_EQ(h.field("swarm-positioning", "stop", "rejected_invalid_angle"), 2) << h.read("swarm-positioning");
  EXPECT_EQ(h.field("swarm-positioning", "stop", "rejected_unknown_receiver"), 1);
  EXPECT_EQ(h.field("swarm-positioning", "stop", "rejected_stale_round"), 1);
  ASSERT_TRUE(w.pump_until([&] { return w.observer().last_phase() == msg::PHASE_CONVERGED; }, 10s))
      << "rounds seen " << w.rounds().size() << ", last status round " << (w.last_status() ? static_cast<int>(w.last_status()->round()) : -1);
  EXPECT_LT(w.rounds().back().score.max_slot_error_m, 1e-6) << "the bad samples cost nothing";
}

TEST(DdsMission, AnonymousEmitterIsResolvedByPositioning) {
  Harness h;
  const std::string out = h.log("swarmctl-run-stdout");
  // FY04 and FY07 (the first round's emitters besides the references) hide their numbers.
  auto& run = h.start("swarmctl-run", {"swarmctl", "run", kScenarios + "cumcm-q1-3.textproto", "--json", "--domain", std::to_string(h.domain()),
                                       "--anonymous", "4,7", "--log-dir", std::filesystem::path(h.log("x")).parent_path().string()},
                      out);
  EXPECT_EQ(Harness::wait_exit(run, 90s), std::optional<int>(0)) << h.read("swarmctl-run");
  const auto lines = json_lines(out);
  ASSERT_GE(lines.size(), 3u);
  EXPECT_TRUE(lines.back()["summary"]["converged"].get<bool>());
  EXPECT_LT(lines.back()["summary"]["max_slot_error_m"].get<double>(), 1e-6);
  EXPECT_LE(lines.back()["summary"]["rounds"].get<int>(), 4) << "named, the mission takes 2 rounds";
  EXPECT_EQ(h.read("swarm-positioning").find("ambiguous_assignment"), std::string::npos) << "listeners are silent: only the hidden drones remain";
}

TEST(DdsMission, StatusAndEchoObserveARunningMission) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto";
  Watcher w(h.domain(), formation_of(sc));
  auto& formation = start_mission(h, sc, {"--round-period-ms", "6000"});
  // Mid-mission: round 1 is done, round 2 is six seconds away.
  ASSERT_TRUE(w.pump_until([&] { return w.last_status() && w.last_status()->round() >= 1; }, 20s)) << h.read("swarm-formation");
  const std::string domain = std::to_string(h.domain());
  // The durable history: the muster's answers (round 0) and round 1's estimates, a sample per round
  // (more than the history holds are asked for: echo stops at its timeout, before round 2).
  auto& echo = h.start("echo", {"swarmctl", "echo", "swarm/position_estimates", "--domain", domain, "--count", "20", "--timeout", "3"},
                       h.log("echo-stdout"));
  auto& status = h.start("status", {"swarmctl", "status", "--json", "--domain", domain, "--wait", "20"}, h.log("status-stdout"));
  EXPECT_EQ(Harness::wait_exit(echo, 30s), std::optional<int>(0)) << h.read("echo");
  EXPECT_EQ(Harness::wait_exit(status, 30s), std::optional<int>(0)) << h.read("status");
  EXPECT_EQ(Harness::wait_exit(formation, 40s), std::optional<int>(0));

  std::ifstream echoed(h.log("echo-stdout"));
  std::set<int> mustered, estimated;  // drones in the last muster answer, drones with a round-1 estimate
  int round1_samples = 0;
  for (std::string line; std::getline(echoed, line);) {
    const auto j = nlohmann::json::parse(line);
    ASSERT_TRUE(j.contains("round") && j.contains("estimates")) << line;
    ASSERT_LE(j["round"].get<int>(), 1) << line;
    if (j["round"].get<int>() == 0) mustered.clear();
    else ++round1_samples;
    for (const auto& e : j["estimates"]) {
      EXPECT_TRUE(e.contains("drone") && e.contains("status") && e.contains("position")) << line;
      EXPECT_EQ(e["round"], j["round"]) << line;
      if (j["round"].get<int>() == 0) {
        EXPECT_EQ(e["status"], "ESTIMATE_NO_MEASUREMENT") << "the muster's answer (enums by their IDL names): " << line;
        mustered.insert(e["drone"].get<int>());
      } else {
        estimated.insert(e["drone"].get<int>());
        // Every estimate carries its protection level and integrity state.
        EXPECT_TRUE(e.contains("protection_level_m") && e.contains("integrity")) << line;
        if (e["status"] == "ESTIMATE_OK") {
          EXPECT_TRUE(e["integrity"] == "INTEGRITY_OK" || e["integrity"] == "INTEGRITY_UNAVAILABLE" || e["integrity"] == "INTEGRITY_ALERT") << line;
        }
      }
    }
  }
  EXPECT_EQ(mustered.size(), 10u) << "the latest muster answer names every drone heard";
  EXPECT_EQ(round1_samples, 1) << "round 1 in one sample";
  EXPECT_EQ(estimated.size(), 10u) << "every drone's round-1 estimate";
  std::ifstream st(h.log("status-stdout"));
  const auto j = nlohmann::json::parse(st);
  EXPECT_GE(j["round"].get<int>(), 1);
  EXPECT_EQ(j["drones"].size(), 10u);
  EXPECT_TRUE(j["phase"] == "PHASE_ADJUSTING" || j["phase"] == "PHASE_CONVERGED") << j.dump();
  EXPECT_TRUE(j.contains("alerts") && j.contains("unavailable") && j.contains("reacquired")) << j.dump();
  int assessed = 0;
  for (const auto& d : j["drones"]) {
    EXPECT_TRUE(d.contains("assessed") && d.contains("fix") && d.contains("protection_level_m") && d.contains("integrity")) << d.dump();
    if (d["assessed"] == true) ++assessed;
  }
  EXPECT_GT(assessed, 0) << "the round's assessed drones carry their level and state: " << j.dump();
}

// The children of a process, from /proc.
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string s((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const auto close = s.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(s.substr(close + 2));
    std::string state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return out;
}

TEST(DdsMission, CtrlCStopsSwarmctlRunAndAllItsChildren) {
  Harness h;
  auto& run = h.start("swarmctl-run", {"swarmctl", "run", kScenarios + "cumcm-q1-3.textproto", "--domain", std::to_string(h.domain()),
                                       "--round-period-ms", "60000", "--log-dir", std::filesystem::path(h.log("x")).parent_path().string()},
                      h.log("swarmctl-run-stdout"));
  std::vector<pid_t> kids;
  const auto until = Clock::now() + 20s;
  while (Clock::now() < until && kids.size() < 12) {
    std::this_thread::sleep_for(100ms);
    kids = children_of(run.pid());
  }
  ASSERT_EQ(kids.size(), 12u);
  std::this_thread::sleep_for(2s);  // mid-mission: round 1 done, round 2 a minute away
  ::kill(run.pid(), SIGINT);
  EXPECT_EQ(Harness::wait_exit(run, 30s), std::optional<int>(130)) << h.read("swarmctl-run");
  for (pid_t k : kids) EXPECT_NE(::kill(k, 0), 0) << "child " << k << " still exists";
  const std::string err = h.read("swarmctl-run");
  EXPECT_NE(err.find("interrupted"), std::string::npos);
  EXPECT_EQ(err.find("unclean exits"), std::string::npos) << err;
}

TEST(DdsMission, ServicesStopCleanlyOnSigtermAndLeaveNoSharedMemory) {
  std::system("fastdds shm clean >/dev/null 2>&1");
  auto segments = [] {
    std::set<std::string> s;
    for (const auto& e : std::filesystem::directory_iterator("/dev/shm"))
      if (e.path().filename().string().rfind("fastrtps_", 0) == 0) s.insert(e.path().filename().string());
    return s;
  };
  const auto before = segments();
  bool used = false;
  {
    Harness h;
    const std::string sc = kScenarios + "cumcm-q1-3.textproto";
    // The default profile has no shared memory (loopback.xml says why); the one that has it.
    const std::map<std::string, std::string> shm{{"FASTRTPS_DEFAULT_PROFILES_FILE", std::string(SWARM_SOURCE_DIR) + "/deploy/fastdds/loopback-shm.xml"}};
    auto& p = h.start("swarm-positioning", {"swarm-positioning", "--scenario", sc}, "", shm);
    auto& f = h.start("swarm-formation", {"swarm-formation", "--scenario", sc, "--start-timeout-ms", "60000"}, "", shm);  // waits for drones that never come
    auto& d = h.start("swarm-drone-3", {"swarm-drone-sim", "--scenario", sc, "--id", "3"}, "", shm);
    std::this_thread::sleep_for(1500ms);
    used = segments() != before;
    EXPECT_EQ(d.stop(), 0);
    EXPECT_EQ(f.stop(), 3) << "stopped by signal";
    EXPECT_EQ(p.stop(), 0);
    EXPECT_NE(h.read("swarm-drone-3").find("event=stop"), std::string::npos);
  }
  EXPECT_TRUE(used) << "the services did not use shared memory: the test would prove nothing";
  EXPECT_EQ(segments(), before) << "every participant removed its shared-memory segments";
}

TEST(DdsMission, AttachedScorerScoresAMissionStartedElsewhere) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto", out = h.log("attach-stdout");
  // Started before the services, as a container or another host would start it.
  auto& attached = h.start("attach", {"swarmctl", "run", kScenarios + sc, "--attach", "--json", "--timeout", "60"}, out);
  std::this_thread::sleep_for(500ms);
  start_mission(h, sc, {});
  ASSERT_EQ(Harness::wait_exit(attached, 70s), std::optional<int>(0)) << h.read("attach");
  const auto lines = json_lines(out);
  expect_same_as_simulate(sc, lines);
  EXPECT_EQ(lines.back()["summary"]["domain"].get<int>(), h.domain()) << "the domain comes from SWARM_DOMAIN_ID";
  EXPECT_EQ(lines.back()["summary"]["processes"].get<int>(), 0) << "attached: launched nothing";
}

// `swarmctl health FILE --max-age S` as a child; its exit status.
int health(Harness& h, const std::string& file, const std::string& max_age) {
  auto& check = h.start("health", {"swarmctl", "health", file, "--max-age", max_age});
  return Harness::wait_exit(check, 10s).value_or(-1);
}

TEST(DdsMission, HealthFileBeatsWhileTheServiceRunsAndGoesStaleWhenItHangs) {
  Harness h;
  const std::string file = h.log("positioning-health");
  EXPECT_EQ(health(h, file, "1.5"), 1) << "no file before the service runs";
  auto& p = h.positioning("cumcm-q1-3.textproto", {"--health-file", file});
  bool healthy = false;
  for (int k = 0; k < 50 && !healthy; ++k) {
    std::this_thread::sleep_for(100ms);
    healthy = health(h, file, "1.5") == 0;
  }
  ASSERT_TRUE(healthy) << h.read("swarm-positioning");
  std::this_thread::sleep_for(2500ms);
  EXPECT_EQ(health(h, file, "1.5"), 0) << "an idle service keeps beating (no samples arrive here)";
  ::kill(p.pid(), SIGSTOP);  // a hung service
  std::this_thread::sleep_for(2500ms);
  EXPECT_EQ(health(h, file, "1.5"), 1) << "a stopped logic thread goes stale";
  ::kill(p.pid(), SIGCONT);
  healthy = false;
  for (int k = 0; k < 50 && !healthy; ++k) {
    std::this_thread::sleep_for(100ms);
    healthy = health(h, file, "1.5") == 0;
  }
  EXPECT_TRUE(healthy) << "beats again once it runs";
  EXPECT_EQ(p.stop(), 0);
  EXPECT_FALSE(std::filesystem::exists(file)) << "a stopped service removes its health file";
}

// Chromium (headless) screenshots the SVG; the pixels must show the picture's marks: the background,
// the emitter rings, both error series and text. A malformed SVG renders as Chromium's XML error page.
void expect_renders_in_chromium(Harness& h, const std::string& svg, const std::string& png) {
  const std::string browser = "/usr/bin/chromium-headless-shell";
  ASSERT_TRUE(std::filesystem::exists(browser)) << "./run.sh setup installs chromium-headless-shell";
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::smatch size;
  ASSERT_TRUE(std::regex_search(text, size, std::regex(R"re(<svg [^>]*width="(\d+)" height="(\d+)")re"))) << "the SVG states its size";
  const int width = std::stoi(size[1]), height = std::stoi(size[2]);
  // No network, no profile: the flags keep Chromium from reaching out (it has nowhere to go here).
  auto& chromium = h.start_external(
      "chromium", {browser, "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
                   "--disable-component-update", "--disable-sync", "--hide-scrollbars", "--user-data-dir=" + h.log("chromium-profile"),
                   fmt::format("--window-size={},{}", width, height), "--screenshot=" + png, "file://" + svg});
  ASSERT_EQ(Harness::wait_exit(chromium, 60s), std::optional<int>(0)) << h.read("chromium");
  const Image image = read_png(png);
  ASSERT_EQ(image.width, width);
  ASSERT_EQ(image.height, height);
  auto count = [&](std::array<int, 3> want, int tolerance) {
    long n = 0;
    for (const auto& p : image.rgb)
      if (std::abs(p[0] - want[0]) <= tolerance && std::abs(p[1] - want[1]) <= tolerance && std::abs(p[2] - want[2]) <= tolerance) ++n;
    return n;
  };
  const long all = static_cast<long>(image.rgb.size());
  EXPECT_LT(count({0xff, 0xdd, 0xdd}, 3), 1000) << "Chromium's banner for malformed XML (it renders up to the error)";
  EXPECT_GT(count({0xf6, 0xf7, 0xf9}, 2), all / 10) << "the page background";
  EXPECT_GT(count({0xff, 0xff, 0xff}, 2), all / 4) << "the panels";
  EXPECT_GT(count({0xf0, 0x8c, 0x00}, 40), 300) << "emitter rings and the emitter raster";
  EXPECT_GT(count({0xd6, 0x33, 0x6c}, 40), 100) << "the max slot error series";
  EXPECT_GT(count({0x1c, 0x7e, 0xd6}, 40), 100) << "the rms slot error series";
  long dark = 0;
  for (const auto& p : image.rgb)
    if (p[0] < 90 && p[1] < 90 && p[2] < 90) ++dark;
  EXPECT_GT(dark, 2000) << "text";
}

TEST(DdsMission, RecordedMissionReplayedIntoAFreshPositioningReproducesItsEstimates) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto", file = h.log("mission") + ".mcap";
  const int recorded_domain = h.domain() + 1;  // the replay goes to h.domain(): nothing of the original run there
  auto& run = h.start("swarmctl-run", {"swarmctl", "run", kScenarios + sc, "--json", "--record", file, "--domain",
                                       std::to_string(recorded_domain), "--log-dir", std::filesystem::path(h.log("x")).parent_path().string()},
                      h.log("swarmctl-run-stdout"));
  ASSERT_EQ(Harness::wait_exit(run, 90s), std::optional<int>(0)) << h.read("swarmctl-run");
  EXPECT_NE(h.read("swarmctl-run").find("(0 dropped)"), std::string::npos) << "run says what it recorded, and that nothing was lost";
  expect_tools_accept(file);
  {
    const recording::McapReader reader(file);
    ASSERT_TRUE(reader.indexed()) << reader.scan_reason();
    EXPECT_EQ(reader.metadata().at(0).metadata.at("domain"), std::to_string(recorded_domain));
    EXPECT_EQ(reader.channel("swarm/bearing_measurement")->metadata.at("dds.domain"), std::to_string(recorded_domain));
  }
  const auto schedules = read_topic(file, dds::kEmitterSchedule);
  const auto estimates = read_topic(file, dds::kPositionEstimates);
  const auto measurements = read_topic(file, dds::kBearingMeasurement);
  const auto commands = read_topic(file, dds::kMotionCommands);
  const auto statuses = read_topic(file, dds::kFormationStatus);
  const sim::MissionResult offline = sim::run_adjustment_mission(load(sc));
  const std::size_t rounds = offline.rounds.size() - 1;  // without round 0
  EXPECT_EQ(schedules.samples.size(), rounds + 1) << "the rounds and the muster";
  std::size_t round_samples = 0;
  for (const auto& r : estimates.samples)
    if (r.round() > 0) {
      ++round_samples;
      EXPECT_EQ(r.estimates().size(), 10u) << "an entry per drone, round " << r.round();
    }
  EXPECT_EQ(round_samples, rounds) << "one sample per round (and the muster's answers)";
  EXPECT_GE(measurements.samples.size(), 6 * rounds) << "every listener's measurement";
  EXPECT_EQ(read_topic(file, dds::kEmitterAnnouncement).samples.size(), 4 * rounds);
  EXPECT_EQ(commands.samples.size(), rounds) << "one sample per round";
  for (const auto& r : commands.samples) EXPECT_EQ(r.commands().size(), 10u) << "an entry per drone";
  ASSERT_FALSE(statuses.samples.empty());
  EXPECT_TRUE(statuses.samples.back().converged());
  EXPECT_FALSE(read_topic(file, dds::kGroundTruth).samples.empty());
  // Log time is when the sample reached the recorder, publish time when its writer wrote it: one host,
  // one clock, so never before (and the recorder was there from the start: within the mission).
  auto received_after_written = [](const auto& topic, const char* name) {
    for (std::size_t k = 0; k < topic.log_times.size(); ++k) {
      EXPECT_GE(topic.log_times[k], topic.publish_times[k]) << name << " message " << k;
      EXPECT_LT(topic.log_times[k] - topic.publish_times[k], 10'000'000'000ull) << name << " message " << k;
    }
  };
  received_after_written(schedules, "schedule");
  received_after_written(estimates, "estimates");
  received_after_written(measurements, "measurement");
  received_after_written(statuses, "status");

  // A fresh positioning on another domain, fed the recorded inputs only.
  EstimateCollector collector(h.domain());
  h.positioning(sc);
  auto& replay = h.start("replay", {"swarmctl", "replay", file, "--topics", "swarm/emitter_schedule,swarm/emitter_announcement,swarm/bearing_measurement",
                                    "--wait-subscribers", "10"},
                         h.log("replay-stdout"));
  ASSERT_EQ(Harness::wait_exit(replay, 60s), std::optional<int>(0)) << h.read("replay");
  // Every (round, drone) recorded: the rounds' estimates and the drones of the last muster answer.
  const auto wanted = recorded_estimates(estimates.samples);
  const auto replayed = collector.wait_for(wanted.size(), 10s);
  ASSERT_EQ(replayed.size(), wanted.size()) << h.read("swarm-positioning");
  for (const auto& [key, want] : wanted) {
    const auto it = replayed.find({static_cast<int>(want.round()), want.drone()});
    ASSERT_NE(it, replayed.end()) << "round " << want.round() << " drone " << want.drone();
    EXPECT_EQ(static_cast<int>(it->second.status()), static_cast<int>(want.status()));
    if (want.round() == 0) {  // the muster's answer holds no position
      EXPECT_TRUE(std::isnan(it->second.position().x()) && std::isnan(want.position().x())) << "drone " << want.drone();
      continue;
    }
    // Noise-free, so 1e-9 m (the criterion of the DDS-versus-simulate tests); that every round was
    // estimated from all its measurements is checked below.
    EXPECT_NEAR(it->second.position().x(), want.position().x(), 1e-9) << "round " << want.round() << " drone " << want.drone();
    EXPECT_NEAR(it->second.position().y(), want.position().y(), 1e-9) << "round " << want.round() << " drone " << want.drone();
  }
  EXPECT_NE(h.read("replay-stdout").find("replayed "), std::string::npos);
  // The fresh positioning estimated every round from every recorded measurement (none closed early).
  const std::map<int, long> measured = measurements_per_round(measurements.samples);
  const std::map<int, long> used = measurements_used_per_round(h.read("swarm-positioning"));
  EXPECT_EQ(used, measured) << h.read("swarm-positioning");

  // The same recording, plotted (the scenario is attached to the recording) ...
  const std::string svg = h.log("mission") + ".svg", png = h.log("mission") + ".png";
  auto& plot = h.start("plot", {"swarmctl", "plot", file, "-o", svg}, h.log("plot-stdout"));
  ASSERT_EQ(Harness::wait_exit(plot, 30s), std::optional<int>(0)) << h.read("plot");
  EXPECT_NE(h.read("plot-stdout").find(fmt::format("({} rounds, converged)", rounds)), std::string::npos) << h.read("plot-stdout");
  // ... and rendered by a real browser.
  expect_renders_in_chromium(h, svg, png);
}

// The drone agent on something that is not the simulator: `--sensor replay:FILE`, a
// recorded bearing log on an airframe that flies nothing. A first mission (all simulated) is
// recorded; one listener's round-1 measurement becomes a replay log; a second mission, identical
// but for that drone, which now reads its log, must locate it in round 1 exactly where the first
// located the simulated drone (noise-free: same schedule, same emitters and signal ids).
TEST(DdsMission, ADroneOnARecordedSensorLogIsLocatedWhereTheSimulatedDroneWas) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto", file = h.log("simulated") + ".mcap";
  const int first_domain = h.domain() + 1;
  auto& run = h.start("swarmctl-run", {"swarmctl", "run", kScenarios + sc, "--json", "--record", file, "--domain", std::to_string(first_domain),
                                       "--log-dir", std::filesystem::path(h.log("x")).parent_path().string()},
                      h.log("swarmctl-run-stdout"));
  ASSERT_EQ(Harness::wait_exit(run, 90s), std::optional<int>(0)) << h.read("swarmctl-run");
  expect_tools_accept(file);
  // A round-1 listener other than the references, its measurement and its round-1 fix.
  const msg::BearingMeasurement* heard = nullptr;
  msg::BearingMeasurement m;
  for (const auto& r : read_topic(file, dds::kBearingMeasurement).samples) {
    m = r;
    if (m.round() == 1 && m.receiver() >= 2) {
      heard = &m;
      break;
    }
  }
  ASSERT_NE(heard, nullptr) << "no round-1 listener in the recording";
  const int id = heard->receiver();
  std::optional<msg::PositionEstimate> first;
  for (const auto& r : read_topic(file, dds::kPositionEstimates).samples)
    for (const auto& e : r.estimates())
      if (e.round() == 1 && e.drone() == id) first = e;
  ASSERT_TRUE(first.has_value());
  ASSERT_EQ(static_cast<int>(first->status()), static_cast<int>(msg::ESTIMATE_OK)) << "the simulated drone was located";
  // Its log, in the replay format (docs/cli.md), and a second line that is not its round.
  nlohmann::json line{{"round", 1}, {"sigma_rad", heard->sigma_rad()}};
  for (const auto& a : heard->angles()) line["angles"].push_back({{"signal_a", a.signal_a()}, {"signal_b", a.signal_b()}, {"rad", a.rad()}});
  for (const auto& b : heard->bearings()) line["bearings"].push_back({{"signal", b.signal()}, {"rad", b.rad()}});
  const std::string log_path = h.log("sensor") + ".jsonl";
  std::ofstream(log_path) << line.dump() << "\n";

  EstimateCollector collector(h.domain());
  h.positioning(sc);
  h.formation(sc, {"--start-timeout-ms", "60000"});
  for (int d = 0; d <= 9; ++d)
    if (d != id) h.drone(sc, d);
  h.start("swarm-drone-" + std::to_string(id), {"swarm-drone", "--scenario", kScenarios + sc, "--id", std::to_string(id), "--sensor", "replay:" + log_path});
  // Round 0's ten answers, then round 1's ten estimates.
  const auto estimates = collector.wait_for(20, 60s);
  const auto it = estimates.find({1, id});
  ASSERT_NE(it, estimates.end()) << h.read("swarm-positioning") << h.read("swarm-drone-" + std::to_string(id));
  EXPECT_EQ(static_cast<int>(it->second.status()), static_cast<int>(msg::ESTIMATE_OK)) << h.read("swarm-positioning");
  EXPECT_NEAR(it->second.position().x(), first->position().x(), 1e-9);
  EXPECT_NEAR(it->second.position().y(), first->position().y(), 1e-9);
  EXPECT_NE(h.read("swarm-drone-" + std::to_string(id)).find("replay"), std::string::npos) << "the drone says which sensor it reads";
}

// Fast DDS Monitor's view: deploy/fastdds/statistics.xml makes a service publish the
// _fastdds_statistics_* topics; the default loopback profile does not.
class WriterTopics : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    topics_.insert(info.info.topicName().to_string());
  }
  std::set<std::string> topics() {
    std::lock_guard lock(mutex_);
    return topics_;
  }

 private:
  std::mutex mutex_;
  std::set<std::string> topics_;
};

std::set<std::string> writer_topics_of_a_positioning_service(Harness& h, const std::string& profile) {
  using namespace eprosima::fastdds::dds;
  WriterTopics listener;
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipant* p = factory->create_participant(h.domain(), factory->get_default_participant_qos(), &listener, StatusMask::none());
  EXPECT_NE(p, nullptr);
  auto& positioning = h.start("swarm-positioning", {"swarm-positioning", "--scenario", kScenarios + std::string("cumcm-q1-3.textproto")}, "",
                              {{"FASTRTPS_DEFAULT_PROFILES_FILE", profile}});
  // Its own topic first (discovery done), then a moment for anything else it has.
  const auto until = Clock::now() + 15s;
  while (Clock::now() < until && !listener.topics().count(std::string(dds::kPositionEstimates.name))) std::this_thread::sleep_for(50ms);
  std::this_thread::sleep_for(1s);
  positioning.stop();
  if (p) {
    p->set_listener(nullptr);
    factory->delete_participant(p);
  }
  return listener.topics();
}

TEST(DdsMission, StatisticsProfileOpensTheFastDdsMonitorTopics) {
  Harness h;
  const std::string deploy = std::string(SWARM_SOURCE_DIR) + "/deploy/fastdds/";
  const auto plain = writer_topics_of_a_positioning_service(h, deploy + "loopback.xml");
  ASSERT_TRUE(plain.count(std::string(dds::kPositionEstimates.name)));
  EXPECT_FALSE(std::any_of(plain.begin(), plain.end(), [](const auto& t) { return t.rfind("_fastdds_statistics_", 0) == 0; }));
  const auto with = writer_topics_of_a_positioning_service(h, deploy + "statistics.xml");
  ASSERT_TRUE(with.count(std::string(dds::kPositionEstimates.name)));
  for (const char* t : {eprosima::fastdds::statistics::HISTORY_LATENCY_TOPIC, eprosima::fastdds::statistics::NETWORK_LATENCY_TOPIC,
                        eprosima::fastdds::statistics::PUBLICATION_THROUGHPUT_TOPIC, eprosima::fastdds::statistics::RTPS_LOST_TOPIC,
                        eprosima::fastdds::statistics::DISCOVERY_TOPIC, eprosima::fastdds::statistics::PHYSICAL_DATA_TOPIC})
    EXPECT_TRUE(with.count(t)) << t;
}

TEST(DdsMission, RecorderKilledWithSigkillLeavesAReadableRecording) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto", file = h.log("killed") + ".mcap";
  auto& rec = h.start("record", {"swarmctl", "record", "-o", file}, h.log("record-stdout"));
  std::this_thread::sleep_for(500ms);
  // Rounds 1.5 s apart: killed mid-mission, a second after round 1's status, while the recorder
  // has round 2's measurements and estimates in the chunk it is filling.
  Watcher w(h.domain(), formation_of(sc));
  auto& formation = start_mission(h, sc, {"--round-period-ms", "1500"});
  ASSERT_TRUE(w.pump_until([&] { return w.last_status() && w.last_status()->round() >= 1; }, 30s)) << h.read("swarm-formation");
  std::this_thread::sleep_for(1200ms);
  h.sigkill(rec.pid());
  Harness::wait_exit(rec, 5s);
  ASSERT_EQ(Harness::wait_exit(formation, 60s), std::optional<int>(0)) << "the mission goes on without its recorder";
  EXPECT_FALSE(recording::McapReader(file).indexed());
  // Readers no one here wrote take its complete chunks ...
  expect_stream_readable(file, 20);
  // ... and so do ours, scanning (no summary): round 1's status was written a second before the kill.
  const auto statuses = read_topic(file, dds::kFormationStatus, /*expect_indexed=*/false);
  ASSERT_FALSE(statuses.samples.empty());
  EXPECT_GE(statuses.samples.back().round(), 1u);
  EXPECT_FALSE(read_topic(file, dds::kPositionEstimates, false).samples.empty());
  const std::uint64_t scanned = recording::McapReader(file).statistics().message_count;
  // Salvaged: an indexed file that @mcap/core's indexed reader accepts, with every message.
  auto& salvage = h.start("salvage", {"swarmctl", "info", "--salvage", file}, h.log("salvage-stdout"));
  ASSERT_EQ(Harness::wait_exit(salvage, 30s), std::optional<int>(0)) << h.read("salvage") << h.read("salvage-stdout");
  EXPECT_NE(h.read("salvage-stdout").find("salvaged "), std::string::npos) << h.read("salvage-stdout");
  const recording::McapReader salvaged(file);
  EXPECT_TRUE(salvaged.indexed());
  EXPECT_EQ(salvaged.statistics().message_count, scanned) << "every message of every complete chunk";
  EXPECT_EQ(read_topic(file, dds::kFormationStatus).samples.size(), statuses.samples.size());
  expect_tools_accept(file);
}

TEST(DdsMission, ReplayOfADamagedRecordingNamesTheByteAndStops) {
  Harness h;
  const std::string file = h.log("damaged") + ".mcap";
  std::uint64_t second_chunk = 0;
  {
    // Two chunks of statuses; the second is damaged below.
    cli::RecordingFile f(file, {h.domain(), "dds_mission_test", ""}, recording::WriterOptions{.chunk_bytes = 1});
    for (std::uint32_t round = 1; round <= 2; ++round) {
      msg::FormationStatus st;
      st.round(round);
      f.write(dds::kFormationStatus, st, 1'000'000'000ull * round, 1'000'000'000ull * round);
    }
  }
  second_chunk = recording::McapReader(file).chunk_indexes().at(1).chunk_start_offset;
  {
    std::fstream f(file, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(static_cast<std::streamoff>(second_chunk + 60));
    f.put('\x7e');
  }
  auto& replay = h.start("replay", {"swarmctl", "replay", file, "--as-fast-as-possible", "--wait-subscribers", "0"}, h.log("replay-stdout"));
  EXPECT_EQ(Harness::wait_exit(replay, 30s), std::optional<int>(1));
  EXPECT_NE(h.read("replay").find("at byte " + std::to_string(second_chunk)), std::string::npos) << h.read("replay");
  EXPECT_NE(h.read("replay-stdout").find("replayed 1 samples"), std::string::npos) << "the chunk before it was published";
  auto& text = h.start("replay-text", {"swarmctl", "replay", kScenarios + "cumcm-q1-3.textproto"});
  EXPECT_EQ(Harness::wait_exit(text, 30s), std::optional<int>(2));
  EXPECT_NE(h.read("replay-text").find("not an MCAP file"), std::string::npos);
}

}  // namespace
}  // namespace swarm::test
