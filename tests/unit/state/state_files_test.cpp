// The services' state files (docs/operations.md "Faults"): what is written is read back exactly, and a damaged
// or foreign file is refused with the field named, never half-used.
#include "drone_state.hpp"
#include "state_file.hpp"
#include "swarm/control/formation.hpp"
#include "swarm/state/state_file_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace swarm {
namespace {

namespace fs = std::filesystem;

class StateFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("swarm-state-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }
  // The message of the error reading `name` as a drone state of `ids`, or "" when it was read.
  std::string drone_error(const std::string& name, const std::vector<int>& ids) const {
    try {
      drone::read_drone_state(path(name), ids);
      return "";
    } catch (const std::exception& e) {
      return e.what();
    }
  }
  fs::path dir_;
};

// A save that is not durable removes the old file and moves the new one to the free name (no rename
// over a file, which ext4 writes out at once). Stopped between the two, the new file is complete at
// PATH.tmp: it is what exists() and read_object() see, and the next save moves it into place first.
TEST_F(StateFiles, ASaveStoppedBetweenRemovingTheOldFileAndMovingTheNewOneLosesNothing) {
  const std::string p = path("s.json");
  state::write_atomically(p, "{\"n\":1}\n", false);
  state::write_atomically(p, "{\"n\":2}\n", false);
  EXPECT_EQ(state::read_object(p)["n"], 2);
  EXPECT_FALSE(fs::exists(p + ".tmp")) << "nothing left beside it";
  // The moment between the unlink and the rename of save 3.
  fs::remove(p);
  write("s.json.tmp", "{\"n\":3}\n");
  EXPECT_TRUE(state::exists(p));
  EXPECT_EQ(state::read_object(p)["n"], 3);
  state::write_atomically(p, "{\"n\":4}\n", false);
  EXPECT_EQ(state::read_object(p)["n"], 4);
  EXPECT_FALSE(fs::exists(p + ".tmp"));
  // Killed while writing the temporary: the old file stands, the part beside it is not read.
  write("s.json.tmp", "{\"n\":");
  EXPECT_EQ(state::read_object(p)["n"], 4);
  fs::remove(p);
  fs::remove(p + ".tmp");
  EXPECT_FALSE(state::exists(p));
  // Durable saves rename over the old file after an fsync.
  state::write_atomically(p, "{\"n\":5}\n", true);
  state::write_atomically(p, "{\"n\":6}\n", true);
  EXPECT_EQ(state::read_object(p)["n"], 6);
}

TEST_F(StateFiles, DroneStateIsReadBackExactly) {
  drone::DroneState s;
  s[3] = {7, 6, 0, {{"x", 0.1 + 0.2}, {"y", -1e-300}, {"yaw", 3.141592653589793}, {"odometry_x", 12.5}}};
  s[4] = {7, 7, 41, {}};
  drone::write_drone_state(path("d.json"), s);
  const drone::DroneState back = drone::read_drone_state(path("d.json"), {4, 3});
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.at(3).last_participated, 7);
  EXPECT_EQ(back.at(3).last_commanded, 6);
  EXPECT_EQ(back.at(4).next_step, 41);
  EXPECT_EQ(back.at(3).airframe, s.at(3).airframe);  // bit for bit: the simulated body does not drift over restarts
  EXPECT_TRUE(back.at(4).airframe.empty());
  EXPECT_FALSE(fs::exists(path("d.json.tmp")));
}

TEST_F(StateFiles, DroneStateOfOtherDronesOrDamagedIsRefusedWithTheFieldNamed) {
  drone::write_drone_state(path("d.json"), {{3, {2, 2, 0, {}}}});
  EXPECT_NE(drone_error("d.json", {3, 4}).find("holds drones [3], this process hosts [3,4]"), std::string::npos) << drone_error("d.json", {3, 4});
  write("cut.json", R"({"version":1,"drones":[{"drone":3,"last_participated":2)");
  EXPECT_NE(drone_error("cut.json", {3}).find("not JSON"), std::string::npos);
  write("nan.json", R"({"version":1,"drones":[{"drone":3,"last_participated":2,"last_commanded":2,"next_step":0,"airframe":{"x":"a"}}]})");
  EXPECT_NE(drone_error("nan.json", {3}).find("drones[0] .airframe.x must be a finite number"), std::string::npos) << drone_error("nan.json", {3});
  write("order.json", R"({"version":1,"drones":[{"drone":3,"last_participated":2,"last_commanded":3,"next_step":0,"airframe":{}}]})");
  EXPECT_NE(drone_error("order.json", {3}).find("last_commanded is after"), std::string::npos);
  write("neg.json", R"({"version":1,"drones":[{"drone":3,"last_participated":-2,"last_commanded":0,"next_step":0,"airframe":{}}]})");
  EXPECT_NE(drone_error("neg.json", {3}).find(".last_participated = -2 is out of range"), std::string::npos) << drone_error("neg.json", {3});
  write("v2.json", R"({"version":2,"drones":[]})");
  EXPECT_NE(drone_error("v2.json", {}).find("version must be 1"), std::string::npos);
}

TEST_F(StateFiles, ADeviceOrAFifoIsNotAStateFile) {
  // Named by mistake, /dev/zero would be read for ever; a FIFO would block the service's start.
  try {
    state::read_object("/dev/zero");
    FAIL() << "/dev/zero was read";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  EXPECT_NE(drone_error("fifo", {}).find("not a regular file"), std::string::npos) << drone_error("fifo", {});
  write("big.json", std::string(state::kMaxStateFileBytes + 1, ' '));
  EXPECT_NE(drone_error("big.json", {}).find("larger than"), std::string::npos);
}

TEST_F(StateFiles, MissionStateIsReadBackAndAForeignDroneRefused) {
  const control::Formation formation = control::Formation::circle(100.0, 9);
  control::MissionState s;
  s.round = 12;
  s.emissions_total = 31;
  s.lost = {4};
  s.station_until = 43;
  s.max_rounds = 55;
  control::DroneBelief b;
  b.position = {1.25, -3.5};
  b.covariance << 0.01, 0.002, 0.002, 0.03;
  b.trusted = true;
  b.last_fix_round = 11;
  b.emissions = 3;
  s.beliefs[2] = b;
  formation_service::write_state_file(path("m.json"), s);
  const control::MissionState back = formation_service::read_state_file(path("m.json"), formation);
  EXPECT_EQ(back.round, 12);
  EXPECT_EQ(back.emissions_total, 31);
  EXPECT_EQ(back.lost, std::set<int>{4});
  EXPECT_EQ(back.station_until, 43);
  EXPECT_EQ(back.max_rounds, 55);
  ASSERT_EQ(back.beliefs.count(2), 1u);
  EXPECT_EQ(back.beliefs.at(2).position, b.position);
  EXPECT_EQ(back.beliefs.at(2).covariance, b.covariance);
  EXPECT_TRUE(back.beliefs.at(2).trusted);
  EXPECT_EQ(back.beliefs.at(2).last_emit_round, -1);

  s.beliefs[77] = b;  // not a drone of a 9-drone formation (ids 0..9)
  formation_service::write_state_file(path("foreign.json"), s);
  try {
    formation_service::read_state_file(path("foreign.json"), formation);
    FAIL() << "a belief of drone 77 was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(".drone = 77 is not a drone of the formation"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swarm
