// The flight scorer's account of lost drones: a drone lost and flown again since is reported as
// back (`back`), not as lost, and its poses from the outage are not counted as missing.
#include "flight_observer.hpp"
#include "scorer_samples.hpp"

#include "swarm/scenario/scenario_file.hpp"

#include <gtest/gtest.h>

namespace swarm::cli {
namespace {

msg::FormationStatus status(int round, const std::map<int, msg::DroneState>& states) { return formation_status(round, msg::PHASE_FLYING, states); }

msg::GroundTruth pose(int drone, int step) {
  msg::GroundTruth g = truth_pose(drone);
  g.step(static_cast<std::uint32_t>(step));
  return g;
}

scenario::Scenario flight_pid() {
  scenario::Scenario s;
  const auto error = scenario::load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/flight-pid.textproto", s);
  EXPECT_FALSE(error) << error->what();
  return s;
}

std::map<int, msg::DroneState> all_ok() {
  std::map<int, msg::DroneState> m;
  for (int id = 0; id <= 6; ++id) m[id] = msg::DRONE_OK;
  return m;
}

TEST(FlightObserver, ADroneLostAndBackIsBackNotLost) {
  FlightObserver o(flight_pid());
  auto states = all_ok();
  o.on_status(status(3, states));
  states[3] = msg::DRONE_LOST;
  o.on_status(status(4, states));
  EXPECT_EQ(o.lost(), (std::set<int>{3}));
  EXPECT_TRUE(o.back().empty());
  states[3] = msg::DRONE_OK;
  o.on_status(status(6, states));
  EXPECT_TRUE(o.lost().empty());
  EXPECT_EQ(o.back(), (std::set<int>{3}));
}

TEST(FlightObserver, ADroneStillLostAtTheEndIsLost) {
  FlightObserver o(flight_pid());
  auto states = all_ok();
  states[5] = msg::DRONE_LOST;
  o.on_status(status(4, states));
  o.on_status(status(9, states));
  EXPECT_EQ(o.lost(), (std::set<int>{5}));
  EXPECT_TRUE(o.back().empty());
}

TEST(FlightObserver, ThePosesOfADroneThatWasLostAreNotCountedMissing) {
  FlightObserver o(flight_pid());
  auto states = all_ok();
  for (int id = 0; id <= 6; ++id) o.on_truth(pose(id, 1));
  for (int id = 0; id <= 6; ++id)
    if (id != 2) o.on_truth(pose(id, 2));
  EXPECT_EQ(o.poses_missing(), 1) << "drone 2's pose of step 2";
  states[2] = msg::DRONE_LOST;
  o.on_status(status(3, states));
  states[2] = msg::DRONE_OK;
  o.on_status(status(5, states));
  EXPECT_EQ(o.poses_missing(), 0) << "lost for a while: its outage is not a scorer's loss";
}

}  // namespace
}  // namespace swarm::cli
