// `swarmctl analyze integrity`: the Stanford regions add up to the estimates, the diagram is drawn.
#include "integrity_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace swarm::cli {
namespace {

TEST(AnalyzeIntegrity, RegionsAddUpToTheEstimatesAndTheDiagramIsWritten) {
  IntegrityOptions o;
  o.scenario_path = std::string(SWARM_SOURCE_DIR) + "/scenarios/cumcm-q1-3-outliers.textproto";
  o.runs = 5;
  o.json = true;
  o.plot_path = ::testing::TempDir() + "stanford.svg";
  std::ostringstream out, err;
  EXPECT_EQ(run_analyze_integrity(o, out, err), 0) << err.str();
  const auto j = nlohmann::json::parse(out.str())["integrity"];
  EXPECT_EQ(j["runs"], 5);
  EXPECT_GT(j["estimates"].get<long>(), 400);
  EXPECT_EQ(j["nominal"].get<long>() + j["misleading"].get<long>() + j["unavailable"].get<long>() + j["alerts"].get<long>(),
            j["estimates"].get<long>());
  EXPECT_GT(j["availability"].get<double>(), 0.5);
  std::ifstream svg(o.plot_path);
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find("<svg"), std::string::npos);
  EXPECT_NE(text.str().find("protection level"), std::string::npos);
  EXPECT_NE(text.str().find("stroke=\"#c00\""), std::string::npos) << "the alert limit's lines";
  std::remove(o.plot_path.c_str());
}

TEST(AnalyzeIntegrity, AFlyingScenarioIsRefusedWithTheReason) {
  IntegrityOptions o;
  o.scenario_path = std::string(SWARM_SOURCE_DIR) + "/scenarios/flight-pid.textproto";
  std::ostringstream out, err;
  EXPECT_EQ(run_analyze_integrity(o, out, err), 2);
  EXPECT_NE(err.str().find("flying scenario"), std::string::npos);
}

}  // namespace
}  // namespace swarm::cli
