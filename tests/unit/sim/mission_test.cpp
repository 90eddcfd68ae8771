// Offline missions end to end: the simulator holds truth, the controller sees measurements only.
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/sim/body.hpp"
#include "swarm/sim/flight.hpp"
#include "swarm/sim/integrity_tally.hpp"
#include "swarm/sim/mission.hpp"
#include "swarm/sim/scoring.hpp"
#include "swarm/sim/sensor.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace swarm::sim {
namespace {

scenario::Scenario load(const char* name) {
  scenario::Scenario s;
  const auto e = scenario::load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".textproto", s);
  EXPECT_FALSE(e.has_value()) << (e ? e->what() : "");
  return s;
}

int max_circle_emitters(const MissionResult& m) {
  std::size_t most = 0;
  for (const RoundRecord& r : m.rounds) most = std::max(most, r.emitters.size());
  return static_cast<int>(most) - 1;  // besides the origin drone
}

TEST(Mission, CumcmQ13NoiseFreeReachesTheHundredMetreCircle) {
  const MissionResult m = run_adjustment_mission(load("cumcm-q1-3"));
  EXPECT_TRUE(m.converged);
  EXPECT_LE(m.rounds_used, 7) << "required";
  EXPECT_LE(m.rounds_used, 4) << "the aim";
  EXPECT_LT(m.rounds.back().score.max_slot_error_m, 1e-6);
  EXPECT_LT(*m.rounds.back().score.radius_spread_m, 1e-6);
  EXPECT_LE(max_circle_emitters(m), 3);
  EXPECT_EQ(m.rounds.front().score.max_slot_error_m, m.rounds.front().score.max_slot_error_m);
  EXPECT_NEAR(m.rounds.front().score.max_slot_error_m, 12.01, 0.01) << "starts from Table 1";
}

TEST(Mission, IndividualEstimationAlsoConvergesButSlower) {
  MissionOverrides o;
  o.individual = true;
  const MissionResult m = run_adjustment_mission(load("cumcm-q1-3"), o);
  EXPECT_LT(m.rounds.back().score.max_slot_error_m, m.rounds.front().score.max_slot_error_m / 10);
}

TEST(Mission, FixedSchedulePolicyRuns) {
  MissionOverrides o;
  o.policy = "fixed-schedule";
  const MissionResult m = run_adjustment_mission(load("cumcm-q1-3"), o);
  ASSERT_GT(m.rounds.size(), 1u);
  EXPECT_EQ(m.rounds[1].emitters, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_LT(m.rounds.back().score.max_slot_error_m, m.rounds.front().score.max_slot_error_m);
}

TEST(Mission, ConeNoiseFreeConverges) {
  const MissionResult m = run_adjustment_mission(load("cumcm-q2-cone"));
  EXPECT_TRUE(m.converged);
  EXPECT_LT(m.rounds.back().score.max_slot_error_m, 1e-6);
  EXPECT_LE(max_circle_emitters(m), 3);
}

TEST(Mission, HexagonCellNoiseFreeConvergesForEverySeed) {
  for (std::uint64_t seed : {1, 2, 3, 4, 5, 6}) {
    MissionOverrides o;
    o.seed = seed;
    const MissionResult m = run_adjustment_mission(load("hexagon"), o);
    EXPECT_TRUE(m.converged) << "seed " << seed;
    EXPECT_LT(m.rounds.back().score.max_slot_error_m, 1e-6) << "seed " << seed;
  }
}

TEST(Mission, HundredDroneCircleConverges) {
  const MissionResult m = run_adjustment_mission(load("circle-100"));
  EXPECT_TRUE(m.converged);
  EXPECT_LT(m.rounds.back().score.max_slot_error_m, 1e-6);
}

TEST(Mission, SameSeedSameMission) {
  MissionOverrides o;
  o.sigma_deg = 0.1;
  const MissionResult a = run_adjustment_mission(load("cumcm-q1-3"), o);
  const MissionResult b = run_adjustment_mission(load("cumcm-q1-3"), o);
  ASSERT_EQ(a.rounds.size(), b.rounds.size());
  for (std::size_t k = 0; k < a.rounds.size(); ++k) EXPECT_EQ(a.rounds[k].score.max_slot_error_m, b.rounds[k].score.max_slot_error_m);
}

TEST(Flight, PidBeatsNoCorrectionOnEveryManoeuvreAndSettles) {
  // flight-pid at its own seed, with the scenario's noise and attitude jitter.
  const scenario::Scenario s = load("flight-pid");
  const FlightResult pid = run_flight_mission(s, {}, true);
  const FlightResult none = run_flight_mission(s, {}, false);
  ASSERT_EQ(pid.legs.size(), 5u);
  ASSERT_EQ(pid.samples.size(), 1280u);
  EXPECT_EQ(pid.emissions_total, 128 * 4);
  // Measured 0.318 m (no correction: 38.3 m, the turns leave it tens of metres behind).
  EXPECT_LT(pid.rms_error_m, 0.4);
  EXPECT_GT(none.rms_error_m, 30.0);
  // The first leg starts from the initial deviation, which no correction can undo at the first
  // sample: the PID must not exceed it. Every later leg, the PID's peak is below no correction's,
  // and every manoeuvre settles below 5 % of the spacing within 10 s.
  EXPECT_LE(pid.legs[0].peak_rms_error_m, none.legs[0].peak_rms_error_m + 1e-9);
  for (std::size_t k = 1; k < pid.legs.size(); ++k) {
    EXPECT_LT(pid.legs[k].peak_rms_error_m, none.legs[k].peak_rms_error_m) << "leg " << k + 1;
    ASSERT_TRUE(pid.legs[k].settling_s.has_value()) << "leg " << k + 1;
    EXPECT_LE(*pid.legs[k].settling_s, 10.0) << "leg " << k + 1;
  }
}

TEST(Flight, TheSameSeedFliesTheSameFlight) {
  const scenario::Scenario s = load("flight-pid");
  MissionOverrides o;
  o.seed = 3;
  const FlightResult a = run_flight_mission(s, o, true), b = run_flight_mission(s, o, true);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) ASSERT_EQ(a.samples[k].rms_slot_error_m, b.samples[k].rms_slot_error_m);
  o.seed = 4;
  EXPECT_NE(run_flight_mission(s, o, true).rms_error_m, a.rms_error_m) << "another seed, other noise";
}

// Mean and worst RMS of `runs` seeded flights from the scenario's seed on.
std::pair<double, double> flight_rms(const scenario::Scenario& s, int runs) {
  double sum = 0.0, worst = 0.0;
  MissionOverrides o;
  for (int k = 0; k < runs; ++k) {
    o.seed = s.simulation().seed() + static_cast<std::uint64_t>(k);
    const double rms = run_flight_mission(s, o, true).rms_error_m;
    sum += rms;
    worst = std::max(worst, rms);
  }
  return {sum / runs, worst};
}

TEST(Flight, AScenarioWithoutGainsFliesTheTunedDefaults) {
  // A 60 m circle of 8 whose controller block says only `correction: true`: the tuned gains fly it.
  scenario::Scenario s = load("flight-circle");
  s.mutable_mission()->mutable_formation()->mutable_circle()->set_radius_m(60);
  s.mutable_mission()->mutable_controller()->Clear();
  s.mutable_mission()->mutable_controller()->set_correction(true);
  // Measured over these 20 seeds: mean 0.364 m, worst 0.395 m (zero gains: 37.7 m).
  const auto [mean, worst] = flight_rms(s, 20);
  EXPECT_LT(mean, 0.40);
  EXPECT_LT(worst, 0.44);
}

TEST(Flight, FliesTheScenariosEmitterPolicy) {
  scenario::Scenario s = load("flight-pid");
  const FlightResult fixed = run_flight_mission(s, {}, true);
  s.mutable_mission()->mutable_emitter_policy()->set_name("crlb-greedy");
  const FlightResult greedy = run_flight_mission(s, {}, true);
  ASSERT_EQ(fixed.rounds.size(), greedy.rounds.size());
  int different = 0;
  for (std::size_t k = 0; k < fixed.rounds.size(); ++k) {
    EXPECT_EQ(greedy.rounds[k].emitters.size(), 4u);
    EXPECT_EQ(greedy.rounds[k].emitters.front(), 0) << "the leader emits first";
    different += greedy.rounds[k].emitters != fixed.rounds[k].emitters;
  }
  EXPECT_GT(different, 0) << "crlb-greedy chose its own emitters, not the fixed rotation";
  MissionOverrides by_option;
  by_option.policy = "crlb-greedy";
  EXPECT_EQ(run_flight_mission(load("flight-pid"), by_option, true).rms_error_m, greedy.rms_error_m) << "simulate --policy flies it too";
  // Measured over these 20 seeds: mean 0.321 m, worst 0.379 m (the fixed schedule: 0.310, 0.394).
  const auto [mean, worst] = flight_rms(s, 20);
  EXPECT_LT(mean, 0.36);
  EXPECT_LT(worst, 0.42);
}

TEST(Kinematics, ReachableTargetsAreReachedExactly) {
  KinematicLimits l{20, 5, 1};
  const Eigen::Vector3d from(0, 0, 100), to(30, 40, 100);
  EXPECT_EQ(move_towards(from, to, 10.0, l), to);
  // 50 m rest to rest at 5 m/s² (top speed not reached): needs 2·sqrt(50/5) = 6.32 s.
  const Eigen::Vector3d partway = move_towards(from, to, 4.0, l);
  EXPECT_NEAR((partway - from).norm(), 5.0 * 16 / 4, 1e-9) << "a·t²/4 in 4 s";
  EXPECT_NEAR((partway - from).normalized().dot((to - from).normalized()), 1.0, 1e-12);
}

TEST(Scoring, CircleShapeMetrics) {
  const control::Formation f = control::Formation::circle(100, 4);
  std::map<int, Eigen::Vector2d> p{{0, {0, 0}}, {1, {100, 0}}, {2, {0, 102}}, {3, {-100, 0}}, {4, {0, -98}}};
  const FormationScore s = score(f, p);
  EXPECT_NEAR(s.max_slot_error_m, 2.0, 1e-12);
  EXPECT_NEAR(*s.radius_spread_m, 4.0, 1e-12);
  EXPECT_NEAR(*s.max_gap_error_deg, 0.0, 1e-9);
  EXPECT_NEAR(s.rms_slot_error_m, std::sqrt(8.0 / 5.0), 1e-12);
}

TEST(Sensor, LevelBearingsAreFormationBearingsMinusHeading) {
  BearingSensor sensor({positioning::MeasurementModel::bearings, 0.0, Eigen::Vector3d::Zero(), 1});
  Body rx;
  rx.id = 5;
  rx.position = Eigen::Vector3d(10, 20, 100);
  rx.attitude = Eigen::Vector3d(0, 0, 0.4);
  Body e;
  e.id = 0;
  e.position = Eigen::Vector3d(40, 50, 100);
  std::mt19937_64 rng(1);
  const auto m = sensor.measure(rx, {&e}, rng);
  ASSERT_EQ(m.bearings.size(), 1u);
  EXPECT_NEAR(m.bearings[0].rad, std::numbers::pi / 4 - 0.4, 1e-12);
}

TEST(Sensor, AttitudeJitterDisturbsTheBearings) {
  BearingSensor sensor({positioning::MeasurementModel::pair_angles, 0.0, Eigen::Vector3d(0.05, 0.05, 0.0), 1});
  Body rx, a, b;
  rx.position = Eigen::Vector3d(0, 0, 100);
  a.id = 1;
  a.position = Eigen::Vector3d(100, 0, 100);
  b.id = 2;
  b.position = Eigen::Vector3d(0, 100, 110);
  std::mt19937_64 rng(3);
  double spread = 0.0;
  for (int k = 0; k < 50; ++k) spread += std::abs(sensor.measure(rx, {&a, &b}, rng).angles[0].rad - std::numbers::pi / 2);
  EXPECT_GT(spread / 50, 1e-4) << "roll/pitch jitter changes the body-frame angle between off-level emitters";
}

// Integrity in an offline mission: seed 2821, whose round-1 outliers, without exclusion and
// re-acquisition, move FY08 35 m the wrong way in one fix and have every later correct fix of it
// rejected as implausible (docs/results/2026-12-25-integrity.md); every estimate scored against
// the truth.
TEST(IntegrityMission, Seed2821NoLongerMovesADroneOnAFaultyFixAndLocksItOut) {
  MissionOverrides o;
  o.seed = 2821;
  const MissionResult m = run_adjustment_mission(load("cumcm-q1-3-outliers"), o);
  for (const RoundRecord& r : m.rounds) EXPECT_LT(r.score.max_slot_error_m, 12.1) << "round " << r.round << " moved a drone away";
  EXPECT_LT(m.rounds.back().score.max_slot_error_m, 0.3);
  IntegrityTally t;
  for (const RoundRecord& r : m.rounds) t.add(r, 3.42);
  EXPECT_GT(t.estimates, 80);
  EXPECT_EQ(t.misleading, 0);
}

TEST(IntegrityMission, EveryEstimateOfARoundIsScoredWithItsProtectionLevel) {
  MissionOverrides o;
  o.seed = 2022;
  const MissionResult m = run_adjustment_mission(load("cumcm-q1-3-outliers"), o);
  ASSERT_GT(m.rounds.size(), 2u);
  for (std::size_t k = 1; k < m.rounds.size(); ++k) {
    const RoundRecord& r = m.rounds[k];
    EXPECT_FALSE(r.integrity.empty()) << "round " << r.round;
    for (const IntegritySample& s : r.integrity) {
      EXPECT_GT(s.protection_level_m, 0.0);
      EXPECT_GE(s.error_m, 0.0);
    }
  }
  // By the last round the swarm is known to well under the alert limit: every estimate is ok.
  for (const IntegritySample& s : m.rounds.back().integrity) {
    EXPECT_EQ(s.state, positioning::IntegrityState::ok) << "FY" << s.drone;
    EXPECT_LT(s.protection_level_m, 3.42);
  }
}

TEST(IntegrityTally, MisleadingRateBoundIsTheClopperPearsonOne) {
  IntegrityTally t;
  t.estimates = 300000;
  EXPECT_NEAR(t.misleading_rate_bound() * 300000, 2.996, 0.01);  // −ln 0.05
  t.misleading = 1;
  EXPECT_NEAR(t.misleading_rate_bound() * 300000, 4.74, 0.01);
}

}  // namespace
}  // namespace swarm::sim
