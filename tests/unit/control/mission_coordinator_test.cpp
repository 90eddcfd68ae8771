// control::Mission, the coordinator both swarm-formation and the offline mission run: its phases,
// membership and timeouts on a virtual clock, without DDS.
#include "swarm/control/mission.hpp"

#include <gtest/gtest.h>

namespace swarm::control {
namespace {

using namespace std::chrono_literals;
using Do = Mission::Do;

Formation hexagon() { return Formation::hexagon(50.0); }

MissionTiming timing() {
  MissionTiming t;
  t.start_timeout = 1000ms;
  t.join_timeout = 5000ms;
  t.round_timeout = 500ms;
  t.muster_timeout = 300ms;
  t.muster_settle = 0ms;
  return t;
}

// A fix exactly on the slot: the drone is where it should be.
EstimateReport on_slot(const Formation& f, int drone, int round) {
  EstimateReport r;
  r.drone = drone;
  r.round = round;
  r.kind = EstimateReport::Kind::fix;
  r.fix.estimate.drone = drone;
  r.fix.estimate.position = *f.slot(drone);
  r.fix.estimate.covariance = Eigen::Matrix2d::Identity() * 1e-4;
  return r;
}

EstimateReport failed(int drone, int round, std::string code) {
  EstimateReport r;
  r.drone = drone;
  r.round = round;
  r.code = std::move(code);
  return r;
}

// Advances the mission through waits (a virtual clock) until it asks for something else.
struct Driver {
  Mission mission;
  MissionTime now{};
  explicit Driver(int max_rounds = 5, AdjustmentConfig config = {}) : mission(hexagon(), std::move(config), max_rounds, timing()) {}

  Mission::Action until_action(std::chrono::milliseconds budget = 60000ms) {
    const MissionTime end = now + budget;
    while (now < end) {
      Mission::Action a = mission.next(now);
      if (a.what != Do::wait) return a;
      now = std::max(now + 1ms, a.until);
    }
    return Mission::Action{};
  }
  void everyone_up(const std::vector<int>& ids) {
    for (int id : ids) {
      mission.drone_joined(id);
      mission.muster_answered(id);
    }
    mission.positioning_present(true);
    mission.links_ready(true);
    mission.muster_acknowledged(true);
  }
  // The muster, then round 1's plan.
  Mission::Action start() {
    EXPECT_EQ(until_action().what, Do::muster);
    return until_action();
  }
  // Answers every participant of the plan with a fix on its slot, or `off_m` beside it (references
  // as references).
  void answer_all(const RoundPlan& plan, double off_m = 0.0) {
    for (const auto& [id, b] : plan.participants) {
      if (b.trusted) {
        EstimateReport r = failed(id, plan.round, "");
        r.kind = EstimateReport::Kind::reference;
        EXPECT_TRUE(mission.estimate(r));
      } else {
        EstimateReport r = on_slot(mission.formation(), id, plan.round);
        r.fix.estimate.position.x() += off_m;
        r.fix.estimate.slot_error_m = off_m;
        EXPECT_TRUE(mission.estimate(r));
      }
    }
  }
};

std::vector<int> all_ids() { return hexagon().ids(); }

TEST(Mission, WaitsForEveryDroneThenMustersThenSchedulesRoundOne) {
  Driver d;
  d.mission.positioning_present(true);
  d.mission.links_ready(true);
  for (int id : {0, 1, 2}) d.mission.drone_joined(id);
  // Before the start timeout, three of seven are not enough.
  EXPECT_EQ(d.mission.next(d.now).what, Do::wait);
  d.now += 500ms;
  EXPECT_EQ(d.mission.next(d.now).what, Do::wait);
  for (int id : {3, 4, 5, 6}) d.mission.drone_joined(id);
  EXPECT_TRUE(d.mission.changed());
  const auto muster = d.mission.next(d.now);
  ASSERT_EQ(muster.what, Do::muster);
  EXPECT_EQ(muster.plan.round, 0);
  EXPECT_TRUE(muster.plan.participants.empty());
  // The muster waits for its acknowledgement and every drone's answer.
  EXPECT_EQ(d.mission.next(d.now).what, Do::wait);
  d.mission.muster_acknowledged(true);
  for (int id : all_ids()) d.mission.muster_answered(id);
  const auto first = d.until_action();
  ASSERT_EQ(first.what, Do::schedule);
  EXPECT_EQ(first.plan.round, 1);
  EXPECT_EQ(first.plan.participants.size(), 7u);
  ASSERT_FALSE(first.plan.emitters.empty());
  EXPECT_EQ(first.plan.emitters.front(), 0);  // origin first
  EXPECT_LE(first.plan.emitters.size(), 4u);
}

TEST(Mission, MusterTimeoutStartsAnywayNamingTheUnheard) {
  Driver d;
  for (int id : all_ids()) d.mission.drone_joined(id);
  d.mission.positioning_present(true);
  d.mission.links_ready(true);
  ASSERT_EQ(d.until_action().what, Do::muster);
  for (int id : {0, 1, 2, 3, 4}) d.mission.muster_answered(id);
  d.mission.muster_acknowledged(true);
  // Drones 5 and 6 never answer: after the muster timeout the mission starts and names them.
  Mission::Action a = d.mission.next(d.now);
  while (a.what == Do::wait && a.unheard.empty()) {
    d.now = std::max(d.now + 1ms, a.until);
    a = d.mission.next(d.now);
  }
  EXPECT_EQ(a.unheard, (std::vector<int>{5, 6}));
  EXPECT_EQ(d.until_action().what, Do::schedule);
}

TEST(Mission, StartsAfterTheStartTimeoutWithTheReferencesAndAddsLateDrones) {
  Driver d;
  d.mission.positioning_present(true);
  d.mission.links_ready(true);
  d.mission.muster_acknowledged(true);
  for (int id : {0, 1, 2, 3, 4, 5}) {
    d.mission.drone_joined(id);
    d.mission.muster_answered(id);
  }
  ASSERT_EQ(d.until_action().what, Do::muster);
  EXPECT_GE(d.now, MissionTime{} + timing().start_timeout);  // not before the start timeout
  const auto r1 = d.until_action();
  ASSERT_EQ(r1.what, Do::schedule);
  EXPECT_EQ(r1.plan.participants.count(6), 0u);
  EXPECT_EQ(d.mission.states().at(6), MemberState::absent);
  // Drone 6 appears during round 1: it is planned with from round 2, believed on its slot.
  d.mission.drone_joined(6);
  d.answer_all(r1.plan);
  const auto report = d.until_action();
  ASSERT_EQ(report.what, Do::report);  // converged but 6 was absent at the start of the round
  const auto r2 = d.until_action();
  ASSERT_EQ(r2.what, Do::schedule);
  EXPECT_EQ(r2.plan.round, 2);
  ASSERT_EQ(r2.plan.participants.count(6), 1u);
  EXPECT_EQ(r2.plan.participants.at(6).position, *hexagon().slot(6));
}

TEST(Mission, ARoundEndsWhenEveryParticipantAnsweredAndIgnoresStaleEstimates) {
  Driver d;
  d.everyone_up(all_ids());
  const auto r1 = d.start();
  ASSERT_EQ(r1.what, Do::schedule);
  EXPECT_FALSE(d.mission.estimate(on_slot(d.mission.formation(), 2, 0)));   // stale round
  EXPECT_FALSE(d.mission.estimate(on_slot(d.mission.formation(), 2, 2)));   // a round not scheduled
  EXPECT_FALSE(d.mission.estimate(on_slot(d.mission.formation(), 42, 1)));  // not a participant
  d.answer_all(r1.plan);
  const MissionTime answered = d.now;
  const auto end = d.until_action();
  EXPECT_EQ(d.now, answered);  // no waiting for the timeout once everyone answered
  ASSERT_EQ(end.what, Do::finished);
  EXPECT_EQ(end.exit_code, 0);
  EXPECT_EQ(end.reason, MissionReason::converged);
  ASSERT_TRUE(end.report);
  EXPECT_EQ(end.report->phase, MissionPhase::converged);
  EXPECT_EQ(end.report->commands.size(), 7u);  // every participant is told its round is over
  for (const auto& [id, c] : end.report->commands) EXPECT_EQ(c.norm(), 0.0) << id;
}

// Station keeping with fixes of 1-σ radius √(2·10⁻⁴) m, 0.01 m of drift per axis a period and a
// 0.05 m target (the radius passes it in the twelfth period of drift after a fix).
AdjustmentConfig station_keeping() {
  AdjustmentConfig c;
  c.quiet_below_m = 0.05;
  c.drift_m = 0.01;
  c.keep_station_rounds = 15;
  return c;
}

// After a round's report: silent periods `first`..`last` (the last converged), then the end.
void expect_quiet_periods_then_the_end(Driver& d, int first, int last) {
  for (int round = first; round <= last; ++round) {
    const auto q = d.until_action();
    ASSERT_EQ(q.what, Do::quiet) << "period " << round;
    EXPECT_EQ(q.report->round, round);
    EXPECT_EQ(q.report->phase, round == last ? MissionPhase::converged : MissionPhase::keeping_station);
    EXPECT_TRUE(q.report->emitters.empty());
    EXPECT_EQ(q.report->commands.size(), 7u);  // everyone holds
  }
  const auto end = d.until_action();
  ASSERT_EQ(end.what, Do::finished);
  EXPECT_EQ(end.exit_code, 0);
  EXPECT_EQ(end.reason, MissionReason::station_kept);
}

// Station keeping: converged at round 1 with fixes of 1-σ radius √(2·10⁻⁴) m; each silent period's
// drift (0.01 m per axis) adds 2·10⁻⁴ m² to the trace, so the radius stays below 0.05 m for eleven
// more periods (2..12) and would pass it in period 13: a round then, silent again after its fixes.
TEST(Mission, KeepingStationIsSilentUntilTheDriftWouldTakeAPredictedErrorPastTheTarget) {
  Driver d(5, station_keeping());
  d.everyone_up(all_ids());
  const auto r1 = d.start();
  ASSERT_EQ(r1.what, Do::schedule);
  d.answer_all(r1.plan);
  const auto report1 = d.until_action();
  ASSERT_EQ(report1.what, Do::report);
  EXPECT_EQ(report1.report->phase, MissionPhase::keeping_station);
  const int emissions = report1.report->emissions_total;
  for (int round = 2; round <= 12; ++round) {
    const auto q = d.until_action();
    ASSERT_EQ(q.what, Do::quiet) << "period " << round;
    EXPECT_EQ(q.report->round, round);
    EXPECT_EQ(q.report->phase, MissionPhase::keeping_station);
    EXPECT_TRUE(q.report->emitters.empty());
    EXPECT_EQ(q.report->emissions_total, emissions);
    EXPECT_EQ(q.report->commands.size(), 7u);  // everyone holds
  }
  // Every untrusted belief has grown by eleven periods of drift.
  for (const auto& [id, b] : d.mission.controller().belief()) {
    if (b.trusted) continue;
    EXPECT_NEAR(b.covariance.trace(), 2e-4 + 11 * 2e-4, 1e-12) << id;
  }
  const auto r13 = d.until_action();
  ASSERT_EQ(r13.what, Do::schedule);
  EXPECT_EQ(r13.plan.round, 13);
  d.answer_all(r13.plan);
  const auto report13 = d.until_action();
  ASSERT_EQ(report13.what, Do::report);
  EXPECT_EQ(report13.report->phase, MissionPhase::keeping_station);
  expect_quiet_periods_then_the_end(d, 14, 16);
}

// A formation restarted from its state file during the watch goes on keeping station to the saved
// end of the watch, with the round budget the watch raised (the scenario's 5 rounds are long past).
TEST(Mission, AFormationResumedDuringTheWatchKeepsStationToTheWatchsEnd) {
  Driver d(5, station_keeping());
  d.everyone_up(all_ids());
  MissionState saved;
  saved.round = 20;
  saved.converged = true;
  saved.station_until = 26;
  saved.max_rounds = 31;
  ASSERT_TRUE(d.mission.resume(saved));
  const auto r21 = d.start();
  ASSERT_EQ(r21.what, Do::schedule);
  EXPECT_EQ(r21.plan.round, 21);
  d.answer_all(r21.plan);
  const auto report = d.until_action();
  ASSERT_EQ(report.what, Do::report);
  EXPECT_EQ(report.report->phase, MissionPhase::keeping_station);
  EXPECT_EQ(d.mission.snapshot().station_until, 26);
  expect_quiet_periods_then_the_end(d, 22, 26);
}

TEST(Mission, MissingEstimatesAtTheRoundTimeoutCountAsUnlocated) {
  Driver d;
  d.everyone_up(all_ids());
  const auto r1 = d.start();
  ASSERT_EQ(r1.what, Do::schedule);
  const MissionTime scheduled = d.now;
  for (const auto& [id, b] : r1.plan.participants)
    if (id != 4 && id != 5) {
      if (b.trusted) {
        EstimateReport r = failed(id, 1, "");
        r.kind = EstimateReport::Kind::reference;
        d.mission.estimate(r);
      } else {
        d.mission.estimate(on_slot(d.mission.formation(), id, 1));
      }
    }
  d.mission.estimate(failed(5, 1, "degenerate_geometry"));
  const auto report = d.until_action();
  ASSERT_EQ(report.what, Do::report);
  EXPECT_EQ(d.now - scheduled, timing().round_timeout);  // it waited for drone 4 exactly that long
  EXPECT_EQ(report.report->outcome.rejected.at("no_estimate"), 1);
  EXPECT_EQ(report.report->outcome.rejected.at("degenerate_geometry"), 1);
  EXPECT_EQ(report.report->unlocated, 2);
  EXPECT_EQ(report.report->states.at(4), MemberState::unlocated);
  EXPECT_EQ(report.report->states.at(2), MemberState::ok);
  EXPECT_FALSE(report.report->outcome.converged);
  EXPECT_EQ(report.report->phase, MissionPhase::adjusting);
}

TEST(Mission, ALostDroneLeavesThePlanFromTheNextRound) {
  Driver d;
  d.everyone_up(all_ids());
  const auto r1 = d.start();
  d.mission.drone_lost(3);
  for (const auto& [id, b] : r1.plan.participants)
    if (!b.trusted) d.mission.estimate(id == 5 ? failed(id, 1, "no_measurement") : on_slot(d.mission.formation(), id, 1));
  Mission::Action a = d.until_action();
  ASSERT_EQ(a.what, Do::report);  // 5 is not located yet; 3 is lost, not absent: no holding
  EXPECT_EQ(a.report->states.at(3), MemberState::lost);
  EXPECT_EQ(a.report->lost, 1);
  const auto r2 = d.until_action();
  ASSERT_EQ(r2.what, Do::schedule);
  EXPECT_EQ(r2.plan.participants.count(3), 0u);
  EXPECT_EQ(std::count(r2.plan.emitters.begin(), r2.plan.emitters.end(), 3), 0);
  d.answer_all(r2.plan);
  const auto end = d.until_action();
  ASSERT_EQ(end.what, Do::finished);
  EXPECT_EQ(end.exit_code, 0);
}

TEST(Mission, ConvergedWhileADroneIsAbsentHoldsSilentUntilTheJoinTimeout) {
  Driver d;
  d.mission.positioning_present(true);
  d.mission.links_ready(true);
  d.mission.muster_acknowledged(true);
  for (int id : {0, 1, 2, 3, 4, 5}) {
    d.mission.drone_joined(id);
    d.mission.muster_answered(id);
  }
  const auto r1 = d.until_action(30000ms);
  ASSERT_EQ(d.until_action().what, Do::schedule);
  (void)r1;
  d.answer_all(RoundPlan{1, {}, d.mission.controller().belief()});
  const auto report = d.until_action();
  ASSERT_EQ(report.what, Do::report);
  EXPECT_EQ(report.reason, MissionReason::holding);
  // Silent: no schedule while holding, until the join timeout ends the mission as converged.
  const auto end = d.until_action();
  ASSERT_EQ(end.what, Do::finished);
  EXPECT_EQ(end.reason, MissionReason::join_timeout);
  EXPECT_EQ(end.exit_code, 0);
  EXPECT_EQ(d.mission.round(), 1);
  EXPECT_EQ(d.mission.emissions_total(), static_cast<int>(report.report->emitters.size()));
}

TEST(Mission, ADroneJoiningEndsTheHoldingAndIsAdjusted) {
  Driver d;
  d.mission.positioning_present(true);
  d.mission.links_ready(true);
  d.mission.muster_acknowledged(true);
  for (int id : {0, 1, 2, 3, 4, 5}) {
    d.mission.drone_joined(id);
    d.mission.muster_answered(id);
  }
  ASSERT_EQ(d.until_action().what, Do::muster);
  const auto r1 = d.until_action();
  ASSERT_EQ(r1.what, Do::schedule);
  d.answer_all(r1.plan);
  ASSERT_EQ(d.until_action().what, Do::report);  // converged, 6 absent: holding
  EXPECT_EQ(d.mission.next(d.now + std::chrono::milliseconds(1000)).what, Do::wait) << "silent while holding";
  d.mission.drone_joined(6);
  const auto r2 = d.until_action();
  ASSERT_EQ(r2.what, Do::schedule) << "the join ends the holding";
  EXPECT_EQ(r2.plan.round, 2);
  EXPECT_EQ(r2.plan.participants.count(6), 1u);
  EXPECT_EQ(d.mission.take_added(), std::vector<int>{6});
  d.answer_all(r2.plan);
  const auto end = d.until_action();
  ASSERT_EQ(end.what, Do::finished);
  EXPECT_EQ(end.reason, MissionReason::converged);
}

TEST(Mission, LosingAReferenceFailsTheMission) {
  Driver d;
  d.everyone_up(all_ids());
  const auto r1 = d.start();
  d.mission.drone_lost(1);  // the axis drone
  for (const auto& [id, b] : r1.plan.participants)
    if (!b.trusted) d.mission.estimate(failed(id, 1, "no_measurement"));
  const auto end = d.until_action();
  ASSERT_EQ(end.what, Do::finished);
  EXPECT_EQ(end.exit_code, 1);
  EXPECT_EQ(end.reason, MissionReason::references_lost);
  EXPECT_EQ(end.report->phase, MissionPhase::failed);
}

TEST(Mission, RunningOutOfRoundsFails) {
  Driver d(2);
  d.everyone_up(all_ids());
  ASSERT_EQ(d.until_action().what, Do::muster);
  for (int round = 1; round <= 2; ++round) {
    const auto r = d.until_action();
    ASSERT_EQ(r.what, Do::schedule);
    for (const auto& [id, b] : r.plan.participants)
      if (!b.trusted) d.mission.estimate(failed(id, round, "ambiguous_position"));
    const auto out = d.until_action();
    if (round == 1) {
      ASSERT_EQ(out.what, Do::report);
    } else {
      ASSERT_EQ(out.what, Do::finished);
      EXPECT_EQ(out.exit_code, 1);
      EXPECT_EQ(out.reason, MissionReason::max_rounds);
    }
  }
}

TEST(Mission, NoPositioningServiceMeansNoStart) {
  Driver d;
  for (int id : all_ids()) d.mission.drone_joined(id);
  d.mission.links_ready(true);
  const auto a = d.until_action();
  ASSERT_EQ(a.what, Do::finished);
  EXPECT_EQ(a.reason, MissionReason::start_failed);
  EXPECT_EQ(a.exit_code, 1);
  EXPECT_EQ(d.mission.round(), 0);
}

TEST(Mission, ReportsForEveryParticipant) {
  RoundEstimates e;
  e.round = 3;
  DroneFix f;
  f.estimate.drone = 2;
  e.fixes.push_back(f);
  e.unlocated[4] = "too_few_emitters";
  SwarmBelief participants;
  participants[0].trusted = true;
  participants[2];
  participants[4];
  participants[5];
  const auto reports = reports_for(e, participants);
  ASSERT_EQ(reports.size(), 4u);
  EXPECT_EQ(reports[0].kind, EstimateReport::Kind::reference);
  EXPECT_EQ(reports[1].kind, EstimateReport::Kind::fix);
  EXPECT_EQ(reports[2].code, "too_few_emitters");
  EXPECT_EQ(reports[3].code, "no_measurement");
  for (const auto& r : reports) EXPECT_EQ(r.round, 3);
}

// A restarted formation: resumed from a saved state it continues at the next round with the saved
// beliefs and emissions; its muster needs the acknowledgement only (drones that mustered before do
// not answer again). Started again at round 1, it would be ignored by everyone.
TEST(Mission, ResumedMissionContinuesAtTheNextRoundWithTheSavedBeliefs) {
  Driver first;
  first.everyone_up(all_ids());
  auto plan = first.start();
  ASSERT_EQ(plan.what, Do::schedule);
  first.answer_all(plan.plan, 5.0);  // off the slots: not converged
  const auto report = first.until_action();
  ASSERT_EQ(report.what, Do::report) << reason_name(report.reason);
  plan = first.until_action();
  ASSERT_EQ(plan.what, Do::schedule);
  ASSERT_EQ(plan.plan.round, 2);
  const MissionState saved = first.mission.snapshot();  // as written before round 2's schedule
  EXPECT_EQ(saved.round, 2);
  EXPECT_EQ(saved.beliefs.size(), all_ids().size());

  Driver again;
  MissionState moved = saved;
  moved.beliefs.at(3).position += positioning::Vec2(0.5, -0.25);  // a belief the restart must keep
  ASSERT_TRUE(again.mission.resume(moved));
  EXPECT_FALSE(again.mission.resume(moved)) << "once";
  for (int id : all_ids()) again.mission.drone_joined(id);
  again.mission.positioning_present(true);
  again.mission.links_ready(true);
  ASSERT_EQ(again.until_action().what, Do::muster);
  EXPECT_EQ(again.mission.next(again.now).what, Do::wait) << "not before the acknowledgement";
  again.mission.muster_acknowledged(true);  // no drone answers the muster
  const Mission::Action settle = again.mission.next(again.now);
  ASSERT_EQ(settle.what, Do::wait);
  EXPECT_TRUE(settle.unheard.empty()) << "resumed drones do not muster again: none is unheard";
  EXPECT_EQ(settle.reason, MissionReason::none) << reason_name(settle.reason);
  const auto next = again.until_action();
  ASSERT_EQ(next.what, Do::schedule);
  EXPECT_EQ(next.plan.round, 3) << "the round after the saved one, never 1";
  EXPECT_TRUE(next.plan.participants.at(3).position.isApprox(moved.beliefs.at(3).position));
  EXPECT_EQ(again.mission.emissions_total(), saved.emissions_total + static_cast<int>(next.plan.emitters.size()));
  EXPECT_TRUE(again.mission.take_added().empty()) << "resumed drones are not new members";
}

// Every drone looks lost (a restarted formation that heard nobody): no schedule without the
// references, and the mission gives up after the join timeout instead of crashing.
TEST(Mission, NoRoundIsScheduledWithoutTheReferences) {
  Driver d;
  d.everyone_up(all_ids());
  auto plan = d.start();
  d.answer_all(plan.plan, 5.0);
  ASSERT_EQ(d.until_action().what, Do::report);
  for (int id : all_ids()) d.mission.drone_lost(id);
  const auto end = d.until_action();
  EXPECT_EQ(end.what, Do::finished);
  EXPECT_EQ(end.reason, MissionReason::references_lost);
  EXPECT_EQ(d.mission.round(), 1);
}

}  // namespace
}  // namespace swarm::control
