// Emitter selection under electromagnetic silence.
#include "swarm/control/policies/crlb_greedy.hpp"
#include "swarm/control/policies/fixed_schedule.hpp"

#include <gtest/gtest.h>

#include <set>

namespace swarm::control {
namespace {

SwarmBelief beliefs(const Formation& f, std::initializer_list<int> trusted, double sigma_m) {
  SwarmBelief b;
  for (const Slot& s : f.slots()) {
    DroneBelief d;
    d.position = s.position;
    d.trusted = std::find(trusted.begin(), trusted.end(), s.id) != trusted.end();
    d.covariance = Eigen::Matrix2d::Identity() * (d.trusted ? 0.0 : sigma_m * sigma_m);
    b[s.id] = d;
  }
  return b;
}

TEST(FixedSchedule, RotatesThroughTheDronesKAtATime) {
  const Formation f = Formation::circle(100, 9);
  FixedSchedulePolicy p(f, 3);
  SwarmBelief b;
  EXPECT_EQ(p.select(1, b), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(p.select(2, b), (std::vector<int>{0, 4, 5, 6}));
  EXPECT_EQ(p.select(3, b), (std::vector<int>{0, 7, 8, 9}));
  EXPECT_EQ(p.select(4, b), (std::vector<int>{0, 1, 2, 3}));
}

TEST(FixedSchedule, SkipsDronesNoLongerInTheBelief) {
  const Formation f = Formation::circle(100, 9);
  FixedSchedulePolicy p(f, 3);
  SwarmBelief b = beliefs(f, {0, 1}, 5.0);
  b.erase(2);  // lost
  EXPECT_EQ(p.select(1, b), (std::vector<int>{0, 1, 3, 4}));
  EXPECT_EQ(p.select(2, b), (std::vector<int>{0, 5, 6, 7}));
}

TEST(CrlbGreedy, EmitsTheOriginPlusAtMostKAndPrefersTheTrustedAxis) {
  const Formation f = Formation::circle(100, 9);
  SwarmBelief b = beliefs(f, {0, 1}, 5.0);
  for (bool cooperative : {true, false}) {
    PolicyConfig c;
    c.max_emitters = 3;
    c.emitters_are_estimated = cooperative;
    CrlbGreedyPolicy p(f, c);
    const auto set = p.select(1, b);
    ASSERT_EQ(set.size(), 4u);
    EXPECT_EQ(set.front(), 0);
    EXPECT_NE(std::find(set.begin(), set.end(), 1), set.end()) << "the trusted FY01 is the best-established emitter";
    EXPECT_EQ(std::set<int>(set.begin(), set.end()).size(), 4u);
  }
}

// A restarted formation that has heard nobody schedules with an empty belief: select() must not
// fill a mask of -1 entries. Nobody, or the origin alone: no crash.
TEST(CrlbGreedy, AnEmptyOrOriginOnlyBeliefSelectsWithoutCrashing) {
  const Formation f = Formation::circle(100, 9);
  PolicyConfig c;
  c.max_emitters = 3;
  CrlbGreedyPolicy p(f, c);
  EXPECT_TRUE(p.select(1, SwarmBelief{}).empty()) << "no origin: no frame, nothing to emit";
  SwarmBelief origin_only;
  origin_only[0] = beliefs(f, {0}, 5.0).at(0);
  EXPECT_EQ(p.select(1, origin_only), std::vector<int>{0});
  SwarmBelief without_origin = beliefs(f, {1}, 5.0);
  without_origin.erase(0);
  EXPECT_TRUE(p.select(1, without_origin).empty());
}

TEST(CrlbGreedy, TheChosenSetScoresNoWorseThanTheFixedSchedule) {
  const Formation f = Formation::circle(100, 9);
  SwarmBelief b = beliefs(f, {0, 1}, 5.0);
  PolicyConfig c;
  c.emitters_are_estimated = false;
  CrlbGreedyPolicy p(f, c);
  FixedSchedulePolicy fixed(f, 3);
  const double best = p.score(p.select(1, b), b, 1);
  for (int r = 1; r <= 3; ++r) EXPECT_LE(best, p.score(fixed.select(r, b), b, 1));
}

TEST(CrlbGreedy, IndividualEstimationDoesNotLetADroneEmitTwiceRunning) {
  // Individually, an emitter is not corrected in its own round: the duty must rotate.
  const Formation f = Formation::circle(100, 9);
  SwarmBelief b = beliefs(f, {0, 1}, 5.0);
  PolicyConfig c;
  c.emitters_are_estimated = false;
  CrlbGreedyPolicy p(f, c);
  const auto first = p.select(1, b);
  for (int id : first) b[id].last_emit_round = 1;
  const auto second = p.select(2, b);
  for (int id : second) {
    if (id != 0 && !b[id].trusted) {
      EXPECT_EQ(std::count(first.begin(), first.end(), id), 0) << "FY0" << id;
    }
  }
}

TEST(CrlbGreedy, LargeSwarmsUseTheGreedyPathAndStillEmitK) {
  const Formation f = Formation::circle(300, 99);
  SwarmBelief b = beliefs(f, {0, 1}, 2.0);
  PolicyConfig c;
  c.emitters_are_estimated = false;
  CrlbGreedyPolicy p(f, c, /*exhaustive_limit=*/100);
  const auto set = p.select(1, b);
  EXPECT_EQ(set.size(), 4u);
  EXPECT_EQ(set.front(), 0);
}

// A large swarm's emitters are the same evenly spread beacons round after round (the estimator's
// history then ties each drone to those alone); with rotate_candidates every drone gets its turn.
TEST(CrlbGreedy, ALargeSwarmEmitsFromTheSameBeaconsUnlessTheCandidatesRotate) {
  const Formation f = Formation::circle(300, 99);
  auto emitters_over = [&](bool rotate) {
    SwarmBelief b = beliefs(f, {0, 1}, 2.0);
    PolicyConfig c;
    c.history = true;
    c.sigma_rad = 1e-3;
    c.rotate_candidates = rotate;
    CrlbGreedyPolicy p(f, c);
    std::set<int> seen;
    for (int round = 1; round <= 12; ++round) {
      const auto set = p.select(round, b);
      seen.insert(set.begin(), set.end());
      for (int id : set) ++b[id].emissions;
    }
    return seen;
  };
  const std::set<int> fixed = emitters_over(false), rotating = emitters_over(true);
  // The origin, the trusted FY01 and the 24 beacons at most (the beacons stay put while nobody joins
  // or is lost).
  EXPECT_LE(fixed.size(), 26u);
  EXPECT_GT(rotating.size(), fixed.size() + 5) << "rotating, the duty spreads over more drones";
}

// Candidate sets are scored on several threads and compared in order: the schedule of every round
// is the one a single thread chooses, exhaustive (9 drones) and greedy (99), with history.
TEST(CrlbGreedy, TheScheduleIsTheSameOnOneThreadOrFour) {
  for (int count : {9, 99}) {
    const Formation f = Formation::circle(count == 9 ? 100 : 300, count);
    SwarmBelief b = beliefs(f, {0, 1}, 2.0);
    PolicyConfig c;
    c.history = true;
    c.sigma_rad = 1e-3;
    PolicyConfig one = c, four = c;
    one.threads = 1;
    four.threads = 4;
    CrlbGreedyPolicy serial(f, one), parallel(f, four);
    std::set<std::vector<int>> distinct;
    for (int round = 1; round <= 4; ++round) {
      const auto expected = serial.select(round, b);
      EXPECT_EQ(parallel.select(round, b), expected) << count << " drones, round " << round;
      distinct.insert(expected);
      for (int id : expected) ++b[id].emissions;
    }
    EXPECT_GT(distinct.size(), 1u) << "the history moves the schedule on (else the test compares little)";
  }
}

}  // namespace
}  // namespace swarm::control
