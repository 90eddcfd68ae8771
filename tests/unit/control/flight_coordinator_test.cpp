// control::FlightCoordinator on a virtual clock: the start, the muster, the paced steps, the waits
// for IMU states, tracks and estimates and their timeouts, membership and the end, as swarm-formation
// and the offline flight both run them.
#include "swarm/control/flight_coordinator.hpp"

#include <gtest/gtest.h>

#include <chrono>

namespace swarm::control {
namespace {

using namespace std::chrono_literals;
using Do = FlightCoordinator::Do;

// A hexagon flying 3 s: 30 steps of 0.1 s, a round every 10 steps.
scenario::FlightPlan plan() {
  scenario::FlightPlan p;
  p.set_time_step_s(0.1);
  p.set_round_period_s(1.0);
  auto* leg = p.add_leg();
  leg->set_duration_s(3.0);
  leg->set_speed_mps(10.0);
  return p;
}

MissionTiming timing() {
  MissionTiming t;
  t.start_timeout = 1000ms;
  t.step_timeout = 200ms;
  t.round_timeout = 300ms;
  t.muster_timeout = 400ms;
  t.muster_settle = 50ms;
  t.time_scale = 1.0;
  return t;
}

struct Flight {
  FlightMission mission{Formation::hexagon(50), FlightGains{}, plan(), "fixed-schedule", {.max_emitters = 3}};
  FlightCoordinator c{mission, timing()};
  MissionTime now{};
  MissionTime first_step{};
  std::vector<int> silent;  // drones whose IMU states never arrive

  // Everyone present, positioning up, links ready, the muster acknowledged and answered.
  void all_in() {
    for (int id : mission.formation().ids()) c.drone_joined(id);
    c.positioning_present(true);
    c.links_ready(true);
    c.muster_acknowledged(true);
    for (int id : mission.formation().ids()) c.muster_answered(id);
  }
  void states(int step) {
    for (int id : c.present())
      if (std::find(silent.begin(), silent.end(), id) == silent.end()) c.imu(id, step, {10.0, 0.0});
  }
  // The next action that is not a wait, moving the clock to each wait's end.
  FlightCoordinator::Action next() {
    for (int k = 0; k < 10000; ++k) {
      const FlightCoordinator::Action a = c.next(now);
      if (a.what != Do::wait) return a;
      EXPECT_GT(a.until, now - 1ms);
      now = std::max(now + 1ms, a.until);
    }
    ADD_FAILURE() << "the coordinator waited for ever";
    return {};
  }
  // Answers a schedule as the drones and positioning would: the leader's track, every estimate.
  void answer(const FlightCoordinator::Action& a, bool track = true) {
    if (track) c.leader_track(a.plan.round, LeaderTrack{.step = a.step, .speed_mps = 10.0, .commanded_speed_mps = 10.0});
    for (const auto& [id, b] : a.plan.participants) {
      EstimateReport r;
      r.drone = id;
      r.round = a.plan.round;
      r.kind = b.trusted ? EstimateReport::Kind::reference : EstimateReport::Kind::failed;
      c.estimate(r);
    }
  }
};

TEST(FlightCoordinator, FliesEveryStepOnTheMissionClockAndCompletes) {
  Flight f;
  f.all_in();
  ASSERT_EQ(f.next().what, Do::muster);
  f.states(0);
  int commands = 0, rounds = 0;
  MissionTime t0{};
  for (;;) {
    const auto a = f.next();
    if (a.what == Do::finished) {
      EXPECT_EQ(a.exit_code, 0);
      EXPECT_EQ(a.reason, FlightReason::completed);
      break;
    }
    if (a.what == Do::schedule) {
      if (a.step == 0) t0 = f.now;
      EXPECT_EQ(a.step % 10, 0) << "a round every round_period_s";
      EXPECT_EQ(a.plan.emitters.front(), 0) << "the leader emits first";
      EXPECT_EQ(a.plan.participants.size(), 7u);
      EXPECT_TRUE(a.imu_late.empty());
      f.answer(a);
      continue;
    }
    ASSERT_EQ(a.what, Do::command);
    EXPECT_EQ(a.step, commands);
    // Paced: step k no earlier than k·0.1 s after the first, at time scale 1.
    EXPECT_GE(f.now - t0, std::chrono::duration_cast<MissionTime::duration>(std::chrono::duration<double>(0.1 * a.step)) - 1us);
    EXPECT_EQ(a.commands.size(), 6u) << "every follower";
    if (a.round) {
      ++rounds;
      EXPECT_FALSE(a.round->late);
      EXPECT_TRUE(a.round->track);
      EXPECT_EQ(a.round->estimates, 7);
    }
    ++commands;
    f.states(a.step + 1);
  }
  EXPECT_EQ(commands, 30);
  EXPECT_EQ(rounds, 3);
  EXPECT_EQ(f.c.late_steps(), 0);
  EXPECT_EQ(f.next().what, Do::finished) << "and stays finished";
}

TEST(FlightCoordinator, AStepWaitsForItsStatesOnlyUntilTheStepTimeout) {
  Flight f;
  f.all_in();
  f.silent = {4};
  ASSERT_EQ(f.next().what, Do::muster);
  f.states(0);
  const auto a = f.next();
  ASSERT_EQ(a.what, Do::schedule);
  EXPECT_EQ(a.imu_late, std::vector<int>{4});
  EXPECT_EQ(f.c.late_steps(), 1);
}

TEST(FlightCoordinator, ARoundWithoutTheTrackOrAnEstimateEndsAtTheRoundTimeout) {
  Flight f;
  f.all_in();
  ASSERT_EQ(f.next().what, Do::muster);
  f.states(0);
  const auto schedule = f.next();
  ASSERT_EQ(schedule.what, Do::schedule);
  const MissionTime scheduled = f.now;
  f.answer(schedule, /*track=*/false);
  const auto command = f.next();
  ASSERT_EQ(command.what, Do::command);
  ASSERT_TRUE(command.round.has_value());
  EXPECT_TRUE(command.round->late);
  EXPECT_FALSE(command.round->track);
  EXPECT_EQ(f.now - scheduled, timing().round_timeout) << "it waited exactly that long";
  // A track for another step, or a stale round, is not taken.
  EXPECT_FALSE(f.c.leader_track(1, LeaderTrack{.step = 3}));
  EXPECT_FALSE(f.c.leader_track(7, LeaderTrack{.step = 60}));
}

TEST(FlightCoordinator, StartsWithoutAnAbsentFollowerAtTheStartTimeoutAndTakesItBackLater) {
  Flight f;
  for (int id : f.mission.formation().ids())
    if (id != 5) f.c.drone_joined(id);
  f.c.positioning_present(true);
  f.c.links_ready(true);
  f.c.muster_acknowledged(true);
  for (int id : f.mission.formation().ids()) f.c.muster_answered(id);
  ASSERT_EQ(f.next().what, Do::muster);
  EXPECT_EQ(f.now - MissionTime{}, timing().start_timeout) << "waited for it until the start timeout";
  EXPECT_EQ(f.c.absent_at_start(), std::vector<int>{5});
  EXPECT_EQ(f.c.states().at(5), MemberState::lost);
  f.states(0);
  auto a = f.next();
  ASSERT_EQ(a.what, Do::schedule);
  EXPECT_EQ(a.plan.participants.count(5), 0u);
  f.answer(a);
  a = f.next();
  ASSERT_EQ(a.what, Do::command);
  EXPECT_EQ(a.commands.size(), 5u);
  // It appears: commanded at once, not waited for until it reports a step under way.
  EXPECT_TRUE(f.c.drone_joined(5));
  EXPECT_EQ(f.c.back().count(5), 1u);
  EXPECT_EQ(f.c.states().at(5), MemberState::unlocated);
  f.silent = {5};
  f.states(1);
  a = f.next();
  ASSERT_EQ(a.what, Do::command);
  EXPECT_TRUE(a.imu_late.empty()) << "a drone catching up is not waited for";
  EXPECT_EQ(a.commands.size(), 6u);
}

TEST(FlightCoordinator, WithoutTheLeaderTheFlightNeverStartsAndLosingItEndsTheFlight) {
  Flight never;
  for (int id : never.mission.formation().ids())
    if (id != 0) never.c.drone_joined(id);
  never.c.positioning_present(true);
  never.c.links_ready(true);
  const auto failed = never.next();
  ASSERT_EQ(failed.what, Do::finished);
  EXPECT_EQ(failed.reason, FlightReason::start_failed);
  EXPECT_EQ(failed.exit_code, 1);
  EXPECT_EQ(never.now - MissionTime{}, 2 * timing().start_timeout);

  Flight f;
  f.all_in();
  ASSERT_EQ(f.next().what, Do::muster);
  f.states(0);
  const auto schedule = f.next();
  f.answer(schedule);
  ASSERT_EQ(f.next().what, Do::command);
  EXPECT_TRUE(f.c.drone_lost(0));
  EXPECT_FALSE(f.c.drone_lost(0)) << "lost once";
  const auto end = f.next();
  ASSERT_EQ(end.what, Do::finished);
  EXPECT_EQ(end.reason, FlightReason::leader_lost);
  EXPECT_EQ(end.exit_code, 1);
}

TEST(FlightCoordinator, TheMusterWaitsForItsAnswersUntilTheMusterTimeout) {
  Flight f;
  for (int id : f.mission.formation().ids()) f.c.drone_joined(id);
  f.c.positioning_present(true);
  f.c.links_ready(true);
  f.c.muster_acknowledged(true);
  for (int id : f.mission.formation().ids())
    if (id != 2) f.c.muster_answered(id);
  ASSERT_EQ(f.next().what, Do::muster);
  const MissionTime mustered = f.now;
  f.states(0);
  const auto a = f.next();
  ASSERT_EQ(a.what, Do::schedule);
  EXPECT_TRUE(a.muster_timeout);
  EXPECT_EQ(a.unheard, std::vector<int>{2});
  EXPECT_EQ(f.now - mustered, timing().muster_timeout + timing().muster_settle);
}

TEST(FlightCoordinator, StaleAndUnknownInputIsRefused) {
  Flight f;
  f.all_in();
  EXPECT_FALSE(f.c.drone_joined(99)) << "no such slot";
  EXPECT_FALSE(f.c.drone_joined(1)) << "already present";
  EXPECT_FALSE(f.c.imu(99, 0, {}));
  EXPECT_FALSE(f.c.imu(1, 31, {})) << "past the plan";
  EXPECT_FALSE(f.c.estimate(EstimateReport{.drone = 1, .round = 1})) << "no round asked for yet";
}

}  // namespace
}  // namespace swarm::control
