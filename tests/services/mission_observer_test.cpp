// The scorer of a DDS mission and the formation status topic's KEEP_LAST 1: a status that a later one
// replaced before it was repaired never comes, and the scorer goes on past it instead of waiting for
// it until the mission has ended (under 20 % loss it would score nothing).
#include "mission_observer.hpp"
#include "scorer_samples.hpp"

#include <gtest/gtest.h>

namespace swarm::cli {
namespace {

msg::FormationStatus status(int round, msg::FormationPhase phase, const std::vector<int>& drones) {
  std::map<int, msg::DroneState> states;
  for (int id : drones) states[id] = msg::DRONE_OK;
  return formation_status(round, phase, states);
}

msg::GroundTruth pose(int drone, int round) {
  msg::GroundTruth g = truth_pose(drone);
  g.round(static_cast<std::uint32_t>(round));
  return g;
}

TEST(MissionObserver, ARoundWhoseStatusALaterOneReplacedIsSkippedAndNamed) {
  const control::Formation formation = control::Formation::circle(100.0, 3);
  MissionObserver observer(formation);
  const std::vector<int> ids = formation.ids();
  for (int id : ids) observer.on_truth(pose(id, 0));
  for (int id : ids) observer.on_truth(pose(id, 2));
  observer.on_status(status(2, msg::PHASE_CONVERGED, ids));  // round 1's status was lost
  const auto initial = observer.next();
  ASSERT_TRUE(initial);
  EXPECT_EQ(initial->round, 0);
  const auto second = observer.next();
  ASSERT_TRUE(second) << "the scorer waited for round 1";
  EXPECT_EQ(second->round, 2);
  EXPECT_EQ(observer.last_phase(), std::optional<msg::FormationPhase>(msg::PHASE_CONVERGED));
  EXPECT_EQ(observer.skipped(), std::vector<int>{1});
  EXPECT_FALSE(observer.next());
}

TEST(MissionObserver, RoundsInOrderSkipNothing) {
  const control::Formation formation = control::Formation::circle(100.0, 3);
  MissionObserver observer(formation);
  const std::vector<int> ids = formation.ids();
  for (int round = 0; round <= 2; ++round)
    for (int id : ids) observer.on_truth(pose(id, round));
  observer.on_status(status(1, msg::PHASE_ADJUSTING, ids));
  ASSERT_TRUE(observer.next());
  ASSERT_EQ(observer.next()->round, 1);
  EXPECT_FALSE(observer.next()) << "round 2 has no status yet";
  observer.on_status(status(2, msg::PHASE_CONVERGED, ids));
  ASSERT_EQ(observer.next()->round, 2);
  EXPECT_TRUE(observer.skipped().empty());
}

}  // namespace
}  // namespace swarm::cli
