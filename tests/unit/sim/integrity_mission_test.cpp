// Integrity in an offline mission: the seed that sent a drone 35 m off for good before exclusion and
// re-acquisition existed, and every estimate scored against the truth.
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/sim/integrity_tally.hpp"
#include "swarm/sim/mission.hpp"

#include <gtest/gtest.h>

namespace swarm::sim {
namespace {

scenario::Scenario load(const char* name) {
  scenario::Scenario s;
  const auto e = scenario::load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".textproto", s);
  EXPECT_FALSE(e.has_value()) << (e ? e->what() : "");
  return s;
}

TEST(IntegrityMission, Seed2821NoLongerMovesADroneOnAFaultyFixAndLocksItOut) {
  // Before: in round 1 outliers passed into one fix, FY08 was moved 35.35 m the wrong way, and every
  // later correct fix of it was rejected as implausible (final max slot error 35.35 m).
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
