// swarm-drone's recorded sensor (--sensor replay:FILE): the log format and its errors.
#include "replay_sensor.hpp"

#include <gtest/gtest.h>

#include <sstream>

namespace swarm::drone {
namespace {

ReplayBearingSource parse(const std::string& text) {
  std::istringstream in(text);
  return ReplayBearingSource::parse(in, "log.jsonl");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ReplayBearingSource, RoundsOfBearingsAndAngles) {
  ReplayBearingSource s = parse(
      "{\"round\":1,\"bearings\":[{\"signal\":7,\"rad\":0.5},{\"signal\":9,\"rad\":-2.0}],\"sigma_rad\":0.002}\n"
      "\n"
      "{\"round\":3,\"angles\":[{\"signal_a\":7,\"signal_b\":11,\"rad\":1.25}]}\n");
  EXPECT_EQ(s.rounds(), 2u);
  EXPECT_EQ(s.sigma_rad(), 0.002);
  EXPECT_EQ(s.heard(1), (std::vector<std::uint32_t>{7, 9}));
  EXPECT_EQ(s.heard(3), (std::vector<std::uint32_t>{7, 11}));
  EXPECT_TRUE(s.heard(2).empty());
  const auto m = s.measure(1);
  ASSERT_EQ(m.bearings.size(), 2u);
  EXPECT_EQ(std::get<int>(m.bearings[1].emitter), 9);
  EXPECT_EQ(m.bearings[1].rad, -2.0);
  EXPECT_EQ(s.measure(3).angles.size(), 1u);
  EXPECT_TRUE(s.measure(2).bearings.empty() && s.measure(2).angles.empty());
}

TEST(ReplayBearingSource, BadLinesNameTheFileTheLineAndTheFault) {
  EXPECT_EQ(error_of("{\"round\":1,\"bearings\":[]}\n{\"round\":1,\"bearings\":[]}\n"), "log.jsonl:2: round 1 appears twice");
  EXPECT_NE(error_of("{\"round\":0,\"bearings\":[]}").find("log.jsonl:1: \"round\" must be an integer >= 1"), std::string::npos);
  EXPECT_NE(error_of("{\"round\":1}").find("exactly one of"), std::string::npos);
  EXPECT_NE(error_of("{\"round\":1,\"bearings\":[{\"signal\":1,\"rad\":\"x\"}]}").find("needs a number \"rad\""), std::string::npos);
  EXPECT_NE(error_of("{\"round\":1,\"angles\":[{\"signal_a\":1,\"signal_b\":2,\"rad\":3.5}]}").find("outside (0,"), std::string::npos);
  EXPECT_NE(error_of("{\"round\":1,\"bearings\":[{\"signal\":-1,\"rad\":0.1}]}").find("unsigned 32-bit signal id"), std::string::npos);
  EXPECT_NE(error_of("{\"round\":1,\"bearings\":[{\"signal\":1,\"rad\":NaN}]}").find("log.jsonl:1: not JSON"), std::string::npos);
  EXPECT_NE(error_of("{\"round\":1,\"bearings\":[{\"signal\":1,\"rad\":0.1}],\"sigma_rad\":-1}").find("sigma_rad"), std::string::npos);
  EXPECT_NE(error_of("[1,2]").find("JSON object"), std::string::npos);
  EXPECT_NE(error_of("\xff\xfe").find("not JSON"), std::string::npos);
}

TEST(ReplayBearingSource, AMissingFileIsRefusedByName) {
  try {
    ReplayBearingSource::load("/nonexistent/log.jsonl");
    FAIL() << "loaded a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/log.jsonl: cannot open"), std::string::npos);
  }
}

}  // namespace
}  // namespace swarm::drone
