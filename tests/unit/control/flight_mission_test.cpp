// control::FlightMission and FlightController: the flying mission's control loop and its filter, as
// the flight coordinator runs them in swarm-formation and the offline flight.
#include "swarm/control/flight_mission.hpp"
#include "swarm/positioning/locate.hpp"
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/sim/airframe.hpp"
#include "swarm/sim/body.hpp"
#include "swarm/sim/mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <set>

namespace swarm::control {
namespace {

scenario::Scenario load(const std::string& name) {
  scenario::Scenario s;
  const auto e = scenario::load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".textproto", s);
  EXPECT_FALSE(e.has_value()) << (e ? e->what() : "");
  return s;
}

FlightMission mission_of(const scenario::Scenario& s) {
  FlightGains g;
  return FlightMission(Formation::hexagon(50), g, s.mission().flight_plan(), "fixed-schedule", {.max_emitters = s.mission().emitter_policy().max_emitters()});
}

TEST(FlightMission, TheFlightPlanInStepsAndRounds) {
  const scenario::Scenario s = load("flight-pid");
  const FlightMission m = mission_of(s);
  ASSERT_EQ(m.legs().size(), 5u);
  EXPECT_EQ(m.legs()[1].first_step, 300);
  EXPECT_EQ(m.legs()[1].steps, 180);
  EXPECT_NEAR(m.legs()[1].turn_rate_rad_s, 5.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(m.steps(), 1280);
  EXPECT_EQ(m.steps_per_round(), 10);
  EXPECT_TRUE(m.emission_step(0));
  EXPECT_FALSE(m.emission_step(5));
  EXPECT_EQ(m.round_of(10), 2);
}

TEST(FlightMission, TheExtrapolatedTrackIsWhereTheLeaderFlies) {
  // The leader eases through every leg change; announced only at emissions, its track extrapolated to
  // every step in between must be exactly what it flew (noise-free IMU).
  const scenario::Scenario s = load("flight-pid");
  FlightMission m = mission_of(s);
  const sim::KinematicLimits limits = sim::kinematic_limits(s.mission());
  const sim::LeaderLimits leading = sim::leader_limits(s.mission());
  sim::Body leader;
  leader.speed_mps = s.mission().flight_plan().leg(0).speed_mps();
  double worst_heading = 0, worst_speed = 0;
  for (int step = 0; step < m.steps(); ++step) {
    const LegSpan& leg = sim::leg_at(m.legs(), step);
    if (m.emission_step(step)) m.leader_track(sim::leader_track(step, leader, {leader.speed_mps, leader.attitude.z()}, leg, leading));
    const LeaderTrack t = m.track_at(step);
    worst_heading = std::max(worst_heading, std::abs(std::remainder(t.heading_rad - leader.attitude.z(), 2 * std::numbers::pi)));
    worst_speed = std::max(worst_speed, std::abs(t.speed_mps - leader.speed_mps));
    sim::fly_leader(leader, leg, m.dt_s(), limits, leading);
  }
  EXPECT_LT(worst_heading, 1e-12);
  EXPECT_LT(worst_speed, 1e-12);
}

// heading_smoothing 0.5: each reading counts half, the other half is the last heading turned by the
// yaw rate commanded since; 1 takes the reading as it is.
TEST(FlightMission, TheSteeringHeadingBlendsTheImuWithTheTurnCommanded) {
  const scenario::Scenario s = load("flight-pid");
  FlightGains g;
  g.correction = false;  // commands copy the leader's turn rate: 0 until it announces one
  g.heading_smoothing = 0.5;
  FlightMission m(Formation::hexagon(50), g, s.mission().flight_plan(), "fixed-schedule", {.max_emitters = s.mission().emitter_policy().max_emitters()});
  m.imu(1, 0, {10.0, 0.0});
  EXPECT_EQ(*m.steering_heading(1), 0.0) << "the first reading as it is";
  m.step(0);
  m.imu(1, 1, {10.0, 0.02});
  EXPECT_NEAR(*m.steering_heading(1), 0.01, 1e-15);
  m.step(1);
  m.imu(1, 2, {10.0, -0.02});
  EXPECT_NEAR(*m.steering_heading(1), -0.005, 1e-15);
  g.heading_smoothing = 1.0;
  FlightMission raw(Formation::hexagon(50), g, s.mission().flight_plan(), "fixed-schedule", {.max_emitters = s.mission().emitter_policy().max_emitters()});
  raw.imu(1, 0, {10.0, 0.0});
  raw.step(0);
  raw.imu(1, 1, {10.0, 0.02});
  EXPECT_EQ(*raw.steering_heading(1), 0.02);
}

TEST(FlightMission, ALostFollowerIsNeitherScheduledNorCommanded) {
  const scenario::Scenario s = load("flight-pid");
  FlightMission m = mission_of(s);
  m.drone_lost(2);
  for (int round = 1; round <= 4; ++round) {
    const RoundPlan p = m.plan((round - 1) * m.steps_per_round());
    EXPECT_EQ(p.emitters.front(), 0);
    EXPECT_EQ(std::count(p.emitters.begin(), p.emitters.end(), 2), 0) << "round " << round;
    EXPECT_EQ(p.participants.count(2), 0u);
    EXPECT_TRUE(p.participants.at(0).trusted);
  }
  for (const VelocityCommand& c : m.step(0)) EXPECT_NE(c.drone, 2);
  EXPECT_EQ(m.step(0).size(), 5u);  // the other five followers; the leader flies its plan
}

// A follower back after an outage (its link returned): commanded at once, from its slot prior (its
// agent flies the steps it missed with that command), but scheduled only once its IMU reports a
// step under way: until then its pose is not that of the step, and a round would wait for it.
TEST(FlightMission, AFollowerBackIsCommandedAtOnceAndScheduledOnceOnTheClock) {
  const scenario::Scenario s = load("flight-pid");
  FlightMission m = mission_of(s);
  const int per_round = m.steps_per_round();
  m.drone_lost(2);
  EXPECT_FALSE(m.catching_up(2));
  m.drone_joined(2);
  EXPECT_TRUE(m.catching_up(2));
  EXPECT_EQ(m.present().count(2), 1u);
  const RoundPlan waiting = m.plan(3 * per_round);
  EXPECT_EQ(waiting.participants.count(2), 0u) << "not scheduled while catching up";
  EXPECT_EQ(std::count(waiting.emitters.begin(), waiting.emitters.end(), 2), 0);
  const std::vector<VelocityCommand> commands = m.step(3 * per_round);
  EXPECT_EQ(std::count_if(commands.begin(), commands.end(), [](const VelocityCommand& c) { return c.drone == 2; }), 1) << "commanded";
  EXPECT_TRUE(m.estimate(2)->isApprox(*m.formation().slot(2))) << "from its slot prior";
  m.imu(2, 4 * per_round, {10.0, 0.0});
  EXPECT_FALSE(m.catching_up(2));
  EXPECT_EQ(m.plan(4 * per_round).participants.count(2), 1u) << "on the clock: scheduled again";
  m.drone_joined(2);
  EXPECT_FALSE(m.catching_up(2)) << "a drone present already is not taken back again";
  m.drone_lost(0);
  m.drone_joined(0);
  EXPECT_FALSE(m.catching_up(0)) << "the leader flies its own plan, on no command";
}

// The correction gate's tests: the speed loop proportional to the along-track error (1 m/s per m),
// corrected once known to 0.5 m, fixes taken as they are reported, the slots known to `slot_prior_m`.
FlightGains gate_test_gains(double slot_prior_m) {
  FlightGains g;
  g.speed = {1.0, 0.0, 0.0, 1e9, 1e9};
  g.correct_below_m = 0.5;
  g.fix_noise_floor_m = 0.0;
  g.slot_prior_m = slot_prior_m;
  return g;
}

// A fix of `id` alone, not located against emitters the filter knows (its error is its own).
int one_fix(FlightController& c, int id, const positioning::Vec2& at, const Eigen::Matrix2d& covariance) {
  return c.on_round({FlightController::Fix{id, at, covariance, std::nullopt, std::nullopt, {}}});
}

// Noise-free bearings from the true positions, located against the emitters at their slots: FY02
// is 1 m off its slot, so every receiver's fix is off too. The filter knows each fix's dependence on
// its emitters and moves FY02, not the receivers (which are on their slots).
TEST(FlightController, AFixLocatedAgainstAMisplacedEmitterMovesTheEmitterNotTheReceiver) {
  FlightGains g;
  g.fix_noise_floor_m = 0.01;
  g.slot_prior_m = 1.0;
  g.imu_heading_noise_rad = 1e-4;
  const Formation f = Formation::hexagon(50);
  FlightController c(f, g);
  std::map<int, positioning::Vec2> truth;
  for (const Slot& s : f.slots()) truth[s.id] = s.position;
  truth[2] += positioning::Vec2(1.0, 0.0);
  const std::vector<int> emitters = {0, 2, 3};
  std::vector<FlightController::Fix> fixes;
  double naive = 0;  // how far the plain fixes are off
  for (int receiver : {1, 4, 5, 6}) {
    positioning::LocateRequest q;
    for (int e : emitters) {
      q.emitters.push_back({e, *f.slot(e)});
      const positioning::Vec2 d = truth.at(e) - truth.at(receiver);
      q.bearings.push_back({e, std::atan2(d.y(), d.x())});  // heading 0: along the track
    }
    q.prior = positioning::Prior{*f.slot(receiver), 20.0};
    q.sigma_rad = 1e-3;
    const auto fix = positioning::locate(q);
    ASSERT_TRUE(fix.ok()) << "receiver " << receiver;
    naive = std::max(naive, (fix->position - truth.at(receiver)).norm());
    FlightController::Fix x{receiver, fix->position, fix->covariance, fix->heading_rad, 0.0, {}};
    for (int e : emitters) x.emitters.emplace_back(e, *f.slot(e));
    fixes.push_back(x);
  }
  ASSERT_GT(naive, 0.3) << "the plain fixes must be off for the test to say anything";
  EXPECT_EQ(c.on_round(fixes), 4);
  EXPECT_EQ(c.on_round({FlightController::Fix{0, {0, 0}, Eigen::Matrix2d::Identity(), std::nullopt, std::nullopt, {}}}), 0)
      << "the leader is not a follower";
  EXPECT_LT((*c.estimate(2) - truth.at(2)).norm(), 0.25) << "FY02 at (" << c.estimate(2)->transpose() << ")";
  for (int receiver : {1, 4, 5, 6})
    EXPECT_LT((*c.estimate(receiver) - truth.at(receiver)).norm(), 0.15) << "FY0" << receiver << " at (" << c.estimate(receiver)->transpose() << ")";
}

TEST(FlightController, ANonFiniteFixIsNotTakenAndPoisonsNothing) {
  FlightGains g;
  FlightController c(Formation::hexagon(50), g);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(one_fix(c, 2, {nan, 0.0}, Eigen::Matrix2d::Identity()), 0);
  EXPECT_EQ(one_fix(c, 2, {10.0, 0.0}, Eigen::Matrix2d::Identity() * nan), 0);
  EXPECT_EQ(c.on_round({FlightController::Fix{2, {10.0, 0.0}, Eigen::Matrix2d::Identity(), nan, 0.0, {}}}), 0);
  const Formation f = Formation::hexagon(50);
  for (const Slot& s : f.slots())
    if (s.id != 0) {
      EXPECT_TRUE(c.estimate(s.id)->allFinite()) << "FY0" << s.id;
      EXPECT_TRUE(c.covariance(s.id)->allFinite()) << "FY0" << s.id;
    }
  EXPECT_EQ(one_fix(c, 2, {26.0, 43.0}, Eigen::Matrix2d::Identity()), 1) << "a finite one still is";
}

TEST(FlightController, FixesAreWeighedByTheirCovariance) {
  FlightGains g;
  g.fix_noise_floor_m = 0.0;
  g.slot_prior_m = 1e4;  // the prior says nothing
  FlightController c(Formation::hexagon(50), g);
  one_fix(c, 2, {10.0, 0.0}, Eigen::Matrix2d::Identity());
  one_fix(c, 2, {12.0, 0.0}, Eigen::Matrix2d::Identity());  // as good: halfway
  EXPECT_NEAR(c.estimate(2)->x(), 11.0, 1e-6);
  EXPECT_NEAR(c.covariance(2)->trace(), 1.0, 1e-6);  // two unit-variance fixes: 1/2 each axis
  one_fix(c, 2, {20.0, 0.0}, Eigen::Matrix2d::Identity() * 1e6);  // a poor fix barely moves it
  EXPECT_NEAR(c.estimate(2)->x(), 11.0, 1e-4);
}

TEST(FlightController, TheFilterStartsFromTheSlotsAndTheReferencesExactlyOnTheirs) {
  FlightGains g;
  g.slot_prior_m = 2.0;
  g.start_on_slot = {1};
  g.speed = {1.0, 0.0, 0.0, 1e9, 1e9};
  FlightController c(Formation::hexagon(50), g);
  EXPECT_EQ(*c.estimate(3), *Formation::hexagon(50).slot(3));
  EXPECT_NEAR(c.covariance(3)->trace(), 8.0, 1e-12);
  EXPECT_EQ(c.covariance(1)->trace(), 0.0);
  // Known exactly but never fixed: it copies the leader (steering on IMU noise would walk it away).
  const FlightState s{9.0, 0.0, 10.0, 0.0, 0.0};
  EXPECT_EQ(c.step(1, s).speed_mps, 10.0);
}

TEST(FlightController, DeadReckoningFollowsWhatWasFlown) {
  FlightGains g;
  FlightController c(Formation::hexagon(50), g);
  // Flying 1 m/s faster than the leader on a straight track for one second: +1 m along the track.
  FlightState s{11.0, 0.0, 10.0, 0.0, 0.0};
  const double before = c.covariance(1)->trace();
  for (int k = 0; k < 10; ++k) c.propagate(1, s, 0.1);
  EXPECT_NEAR(c.estimate(1)->x(), 51.0, 1e-12);
  EXPECT_NEAR(c.estimate(1)->y(), 0.0, 1e-12);
  // Dead reckoning adds its own drift, and the track heading's error turns the 11 m/s flown: 11 m
  // across the track per radian after one second.
  const double b = g.imu_heading_noise_rad;
  EXPECT_NEAR(c.covariance(1)->trace() - before, 2 * g.dead_reckoning_noise_m * g.dead_reckoning_noise_m + 121.0 * b * b, 1e-12);
}

// Noise-free bearing fixes of the receivers `ids`, on their slots, against FY00, FY02 and FY03 on
// theirs; each with the IMU's heading to the announced track `imu_to_track` (the fixes' own headings,
// against the emitters, say 0: every drone flies along the true track).
std::vector<FlightController::Fix> fixes_on_slots(const Formation& f, const std::vector<int>& ids, double imu_to_track) {
  std::vector<FlightController::Fix> fixes;
  for (int receiver : ids) {
    positioning::LocateRequest q;
    for (int e : {0, 2, 3}) {
      q.emitters.push_back({e, *f.slot(e)});
      const positioning::Vec2 d = *f.slot(e) - *f.slot(receiver);
      q.bearings.push_back({e, std::atan2(d.y(), d.x())});
    }
    q.prior = positioning::Prior{*f.slot(receiver), 20.0};
    q.sigma_rad = 1e-4;
    const auto fix = positioning::locate(q);
    if (!fix.ok()) {
      ADD_FAILURE() << "FY0" << receiver << " not located";
      continue;
    }
    FlightController::Fix x{receiver, fix->position, fix->covariance, fix->heading_rad, imu_to_track, {}};
    for (int e : {0, 2, 3}) x.emitters.emplace_back(e, *f.slot(e));
    fixes.push_back(x);
  }
  return fixes;
}

// The heading-error tests' filter: drones known on their slots to 1 cm, no dead-reckoning drift, one
// IMU reading good to 0.005 rad, so what moves an estimate is the track heading's error alone.
FlightGains heading_error_gains() {
  FlightGains g;
  g.fix_noise_floor_m = 0.01;
  g.slot_prior_m = 0.01;
  g.dead_reckoning_noise_m = 0.0;
  g.imu_heading_noise_rad = 0.005;
  return g;
}

// Followers on their slots fly exactly along the track, while the leader's announcement says its
// heading is 0.01 rad more than it is: every follower's IMU heading to the track reads -0.01. The
// round's fix headings say 0; the filter takes the difference as the announcement's error, common to
// all, and flies on the corrected heading: dead reckoning no longer drifts across the track. The
// next announcement, blended in with weight w, keeps (1 - w) of what was measured.
TEST(FlightController, TheAnnouncedTracksHeadingErrorIsMeasuredByTheFixesAndFlownOn) {
  const FlightGains g = heading_error_gains();
  const Formation f = Formation::hexagon(50);
  constexpr double kOff = 0.01;
  const FlightState s{10.0, 0.0, 10.0, kOff, 0.0};  // own IMU 0, the announced track at +0.01
  auto drift = [&](bool measured, std::optional<double> next_announcement) {
    FlightController c(f, g);
    c.on_announcement(1.0);
    if (measured) {
      EXPECT_EQ(c.on_round(fixes_on_slots(f, {1, 4, 5, 6}, -kOff)), 4);
    }
    if (next_announcement) c.on_announcement(*next_announcement);
    for (int k = 0; k < 10; ++k) c.propagate(1, s, 0.1);
    return c.estimate(1)->y() - f.slot(1)->y();
  };
  const double unmeasured = drift(false, std::nullopt);
  EXPECT_NEAR(unmeasured, -10.0 * std::sin(kOff), 1e-9) << "unmeasured, the announcement's error is flown as a turn";
  // Four fix headings, each as uncertain as the one reading the announcement's error came from: 4/5
  // of it is measured, 1/5 is left.
  EXPECT_NEAR(drift(true, std::nullopt) / unmeasured, 0.2, 0.03) << "measured, it is taken out";
  // Blended with weight 0.25, the new reading's error is unknown again: 3/4 of the 4/5 stays known.
  EXPECT_NEAR(drift(true, 0.25) / unmeasured, 1.0 - 0.75 * 0.8, 0.03);
}

// The track heading's error measured after dead reckoning on it moves what was reckoned: FY01 flew
// on the announced track for a second, then the other receivers' fix headings say the track in use
// was 0.01 rad left of the true one (b > 0), so FY01 really flew left of where it was reckoned.
TEST(FlightController, AHeadingErrorMeasuredLaterMovesWhatWasReckonedOnIt) {
  const FlightGains g = heading_error_gains();
  const Formation f = Formation::hexagon(50);
  FlightController c(f, g);
  c.on_announcement(1.0);
  const FlightState s{10.0, 0.0, 10.0, 0.0, 0.0};
  for (int k = 0; k < 10; ++k) c.propagate(1, s, 0.1);
  const double before = c.estimate(1)->y();
  constexpr double kOff = 0.01;
  ASSERT_EQ(c.on_round(fixes_on_slots(f, {4, 5, 6}, -kOff)), 3);  // FY01 neither measured nor emitting
  // Three headings against one reading's prior: 3/4 of 0.01 rad, at 10 m/s for 1 s.
  EXPECT_NEAR(c.estimate(1)->y() - before, 0.75 * 10.0 * kOff, 0.015);
}

// A follower fixed early is not corrected while the others are unknown; the formation is, once every
// present follower is known (a lost one does not count), or kRoundsApart rounds after the first fix.
TEST(FlightController, TheFormationIsCorrectedAsOne) {
  const FlightGains g = gate_test_gains(1.0);
  const Formation f = Formation::hexagon(50);
  const FlightState s{10.0, 0.0, 10.0, 0.0, 0.0};
  auto behind = [&](int id) -> positioning::Vec2 { return *f.slot(id) - positioning::Vec2(2.0, 0.0); };  // 2 m behind its slot
  auto fix_all_but = [&](FlightController& c, std::set<int> left_out) {
    std::vector<FlightController::Fix> fixes;
    for (int id = 1; id <= 6; ++id)
      if (!left_out.count(id)) fixes.push_back({id, behind(id), Eigen::Matrix2d::Identity() * 0.01, std::nullopt, std::nullopt, {}});
    c.on_round(fixes);
  };
  {
    FlightController c(f, g);
    fix_all_but(c, {6});
    EXPECT_EQ(c.step(1, s).speed_mps, 10.0) << "known, but FY06 is not: copies the leader";
    fix_all_but(c, {});
    EXPECT_GT(c.step(1, s).speed_mps, 10.0) << "every follower known: corrected";
  }
  {
    FlightController c(f, g);
    c.drone_lost(6);
    fix_all_but(c, {6});
    EXPECT_GT(c.step(1, s).speed_mps, 10.0) << "a lost follower does not hold the others back";
  }
  {
    FlightController c(f, g);
    for (int r = 0; r < FlightController::kRoundsApart; ++r) {
      fix_all_but(c, {6});
      EXPECT_EQ(c.step(1, s).speed_mps, 10.0) << "round " << r + 1;
    }
    fix_all_but(c, {6});
    EXPECT_GT(c.step(1, s).speed_mps, 10.0) << "FY06 is never fixed: the others do not wait for ever";
  }
  {
    // Lost, fixed meanwhile by nobody, back: it starts over from its slot prior and is not corrected
    // until it is fixed again.
    FlightController c(f, g);
    fix_all_but(c, {});
    c.drone_lost(6);
    c.drone_joined(6);
    EXPECT_EQ(*c.estimate(6), *f.slot(6));
    EXPECT_NEAR(c.covariance(6)->trace(), 2.0, 1e-12);
    EXPECT_EQ(c.step(6, s).speed_mps, 10.0);
    fix_all_but(c, {});
    EXPECT_GT(c.step(6, s).speed_mps, 10.0);
  }
}

// The mission tells its controller who is gone: a lost follower holds nobody's correction back.
// Two rounds (the first round's emitters are fixed in the second), every receiver but FY06 located
// on its slot, FY01 10 cm behind it (within what its 5 cm prior lets the innovation test take: 2 m
// would be refused, see AFixFarOutsideThePredictionIsRefused...); FY06 never located.
TEST(FlightMission, ALostFollowerDoesNotHoldTheOthersCorrectionBack) {
  const scenario::Scenario s = load("flight-pid");
  const FlightGains g = gate_test_gains(0.05);
  const Formation f = Formation::hexagon(50);
  const double v = s.mission().flight_plan().leg(0).speed_mps();
  auto speed_of_fy01 = [&](bool lose_fy06) {
    FlightMission m(f, g, s.mission().flight_plan(), "fixed-schedule", {.max_emitters = 2});  // the leader and two followers emit: round 2 fixes round 1's
    if (lose_fy06) m.drone_lost(6);
    double speed = std::numeric_limits<double>::quiet_NaN();
    for (int round = 1; round <= 2; ++round) {
      const int step = (round - 1) * m.steps_per_round();
      const RoundPlan p = m.plan(step);
      m.leader_track({step, v, v, 2.0, 0.0, 0.0, 0.0, 0.0});
      std::vector<EstimateReport> reports;
      for (const auto& [id, b] : p.participants) {
        if (id == 0 || id == 6 || std::find(p.emitters.begin(), p.emitters.end(), id) != p.emitters.end()) continue;
        EstimateReport r;
        r.drone = id;
        r.round = round;
        r.kind = EstimateReport::Kind::fix;
        r.fix.estimate.position = *f.slot(id) - (id == 1 ? positioning::Vec2(0.1, 0.0) : positioning::Vec2::Zero());
        r.fix.estimate.covariance = Eigen::Matrix2d::Identity() * 1e-6;
        reports.push_back(r);
      }
      m.estimates(round, reports);
      for (const VelocityCommand& c : m.step(step))
        if (c.drone == 1) speed = c.speed_mps;
    }
    return speed;
  };
  EXPECT_EQ(speed_of_fy01(false), v) << "FY06 present and never fixed: the formation waits";
  EXPECT_GT(speed_of_fy01(true), v) << "FY06 lost: FY01 speeds up towards its slot";
}

// The innovation test: a fix far outside what the filter predicts is refused, not steered on; a
// second one that agrees with it (the filter was wrong, not the fixes) re-acquires the follower.
TEST(FlightController, AFixFarOutsideThePredictionIsRefusedAndTwoAgreeingOnesReacquire) {
  const Formation f = Formation::hexagon(50);
  FlightController c(f, gate_test_gains(0.05));
  const positioning::Vec2 off = *f.slot(2) + positioning::Vec2(3.0, 0.0);
  const Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * 1e-4;
  EXPECT_EQ(one_fix(c, 2, off, cov), 0);
  EXPECT_EQ(c.refused(), 1);
  EXPECT_LT((*c.estimate(2) - *f.slot(2)).norm(), 1e-12) << "the refused fix moved nothing";
  EXPECT_EQ(one_fix(c, 2, off + positioning::Vec2(0.005, 0.0), cov), 0);
  EXPECT_EQ(c.reacquired(), 1);
  EXPECT_LT((*c.estimate(2) - (off + positioning::Vec2(0.005, 0.0))).norm(), 1e-12) << "re-initialised from the newer fix";
  // From there on the fixes agree with the filter again and are taken.
  EXPECT_EQ(one_fix(c, 2, off + positioning::Vec2(0.01, 0.0), cov), 1);
}

TEST(FlightController, TwoRefusedFixesThatDisagreeReacquireNothing) {
  const Formation f = Formation::hexagon(50);
  FlightController c(f, gate_test_gains(0.05));
  const Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * 1e-4;
  one_fix(c, 2, *f.slot(2) + positioning::Vec2(3.0, 0.0), cov);
  one_fix(c, 2, *f.slot(2) + positioning::Vec2(0.0, -3.0), cov);
  EXPECT_EQ(c.refused(), 2);
  EXPECT_EQ(c.reacquired(), 0);
  EXPECT_LT((*c.estimate(2) - *f.slot(2)).norm(), 1e-12);
}

}  // namespace
}  // namespace swarm::control
