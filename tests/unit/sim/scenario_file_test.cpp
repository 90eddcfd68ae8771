// Scenario files: the shipped ones load; syntax and semantic errors name file, line and field.
#include "swarm/scenario/scenario_file.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

namespace swarm::scenario {
namespace {

TEST(ScenarioFile, ShippedScenariosLoad) {
  for (const char* name : {"cumcm-q1-3", "cumcm-q1-3-outliers", "cumcm-q2-cone", "hexagon", "circle-100", "flight-pid", "flight-circle"}) {
    Scenario s;
    const auto e = load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".textproto", s);
    EXPECT_FALSE(e.has_value()) << (e ? e->what() : "");
    EXPECT_EQ(s.name(), name);
  }
}

TEST(ScenarioFile, TheServicesPartHasNoTruth) {
  Scenario s;
  ASSERT_FALSE(load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/flight-pid.textproto", s).has_value());
  ASSERT_TRUE(s.has_initial());
  const Scenario m = mission_only(s);
  EXPECT_FALSE(m.has_initial()) << "initial positions and deviations are the simulator's";
  EXPECT_FALSE(m.has_seed());
  EXPECT_FALSE(m.noise().has_attitude_jitter_deg());
  Scenario dirty;
  ASSERT_FALSE(load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/cumcm-q1-3-outliers.textproto", dirty).has_value());
  EXPECT_GT(dirty.noise().outlier_fraction(), 0.0);
  EXPECT_FALSE(mission_only(dirty).noise().has_outlier_fraction()) << "the outlier model is the simulated sensor's";
  EXPECT_FALSE(mission_only(dirty).noise().has_outlier_deg());
  // What the services need stays.
  EXPECT_EQ(m.noise().bearing_sigma_deg(), s.noise().bearing_sigma_deg());
  EXPECT_EQ(m.formation().SerializeAsString(), s.formation().SerializeAsString());
  EXPECT_EQ(m.controller().SerializeAsString(), s.controller().SerializeAsString());
  EXPECT_EQ(m.flight_plan().SerializeAsString(), s.flight_plan().SerializeAsString());
  EXPECT_EQ(m.measurement(), s.measurement());
}

// The large swarm's candidates rotate only when the scenario says so, and the services' part keeps it.
TEST(ScenarioFile, RotatingCandidatesIsTheScenariosChoiceAndTheServicesSeeIt) {
  Scenario s;
  ASSERT_FALSE(parse_scenario("formation { circle { radius_m: 100 count: 40 } }\n", "a.textproto", s).has_value());
  EXPECT_FALSE(s.emitter_policy().rotate_candidates());
  ASSERT_FALSE(
      parse_scenario("formation { circle { radius_m: 100 count: 40 } }\nemitter_policy { rotate_candidates: true }\n", "b.textproto", s).has_value());
  EXPECT_TRUE(s.emitter_policy().rotate_candidates());
  EXPECT_TRUE(mission_only(s).emitter_policy().rotate_candidates());
}

TEST(ScenarioFile, SyntaxErrorNamesFileLineAndColumn) {
  Scenario s;
  const auto e = parse_scenario("name: \"x\"\nformation { circle { radius_m: 100 }\nstop { tolerance_m: }\n", "bad.textproto", s);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file, "bad.textproto");
  EXPECT_EQ(e->line, 3);
  EXPECT_GT(e->column, 0);
  EXPECT_NE(e->what().find("bad.textproto:3:"), std::string::npos) << e->what();
}

TEST(ScenarioFile, UnknownFieldIsASyntaxErrorWithItsLine) {
  Scenario s;
  const auto e = parse_scenario("formation { circle { radius_m: 100 } }\nnoise { sigma: 3 }\n", "f.textproto", s);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->line, 2);
  EXPECT_NE(e->message.find("sigma"), std::string::npos) << e->message;
}

TEST(ScenarioFile, SemanticErrorNamesTheFieldAndWhereItWasWritten) {
  Scenario s;
  const auto e = parse_scenario("name: \"x\"\n\nformation {\n  circle {\n    radius_m: -5\n  }\n}\n", "neg.textproto", s);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "formation.circle.radius_m");
  EXPECT_EQ(e->line, 5);
  EXPECT_NE(e->what().find("neg.textproto:5:"), std::string::npos) << e->what();
}

TEST(ScenarioFile, InitialPositionOfAnUnknownDroneIsRejectedAtItsLine) {
  Scenario s;
  const auto e = parse_scenario(
      "formation { circle { count: 9 } }\ninitial {\n  drone { id: 3 polar { rho_m: 100 theta_deg: 80 } }\n  drone { id: 12 polar { rho_m: 1 theta_deg: 0 } }\n}\n",
      "ids.textproto", s);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "initial.drone[1].id");
  EXPECT_EQ(e->line, 4);
}

TEST(ScenarioFile, TooManyEmittersAndMissingFormationAreRejected) {
  Scenario s;
  EXPECT_EQ(parse_scenario("name: \"x\"\n", "none.textproto", s)->field, "formation");
  const auto e = parse_scenario("formation { hexagon {} }\nemitter_policy { max_emitters: 6 }\n", "k.textproto", s);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "emitter_policy.max_emitters");
  EXPECT_EQ(e->line, 2);
}

// Issue 13, defect 6: a circle of 2147483647 drones ran 29 s to 2.1 GB and died of bad_alloc; 100,000
// drones or 20,000 slots ran silently past 20 s; radii of 1e308 ran and printed null errors. Refused
// at load, before any work, with the field named.
TEST(ScenarioFile, LimitsAreEnforcedBeforeAnyWork) {
  Scenario s;
  for (const char* count : {"2147483647", "100000", "1024"}) {
    const auto e = parse_scenario(fmt::format("formation {{ circle {{ radius_m: 100 count: {} }} }}\n", count), "big.textproto", s);
    ASSERT_TRUE(e.has_value()) << count;
    EXPECT_EQ(e->field, "formation.circle.count") << count;
  }
  EXPECT_FALSE(parse_scenario("formation { circle { radius_m: 100 count: 1023 } }\nemitter_policy { max_emitters: 3 }\n", "max.textproto", s))
      << "1024 drones (the IDL's MAX_DRONES) are allowed";
  const auto radius = parse_scenario("formation { circle { radius_m: 1e308 count: 9 } }\n", "far.textproto", s);
  ASSERT_TRUE(radius.has_value());
  EXPECT_EQ(radius->field, "formation.circle.radius_m");
  std::string slots = "formation { slots {";
  for (int i = 0; i < 20000; ++i) slots += fmt::format(" slot {{ id: {} x_m: {} y_m: 0 }}", i, i);
  slots += " } }\n";
  const auto many = parse_scenario(slots, "slots.textproto", s);
  ASSERT_TRUE(many.has_value());
  EXPECT_EQ(many->field, "formation.slots");
  const auto huge = parse_scenario("formation { slots { slot { id: 0 x_m: 0 y_m: 0 } slot { id: 1 x_m: 1e300 y_m: 0 } slot { id: 2 x_m: 0 y_m: 5 } } }\n",
                                   "coord.textproto", s);
  ASSERT_TRUE(huge.has_value());
  EXPECT_EQ(huge->field, "formation.slots.slot[1]");
  EXPECT_TRUE(parse_scenario(std::string(kMaxFileBytes + 1, ' '), "blank.textproto", s).has_value());
  const std::string nine = "formation { circle { radius_m: 100 count: 9 } }\n";
  for (const auto& [text, field] : {std::pair{"noise { outlier_fraction: 0.6 }", "noise.outlier_fraction"},
                                    {"noise { outlier_fraction: nan }", "noise.outlier_fraction"},
                                    {"noise { outlier_deg: -1 }", "noise.outlier_deg"},
                                    {"emitter_policy { quiet_below_m: -0.1 }", "emitter_policy.quiet_below_m"},
                                    {"noise { drift_m: -0.01 }", "noise.drift_m"},
                                    {"noise { drift_m: inf }", "noise.drift_m"},
                                    {"stop { keep_station_rounds: -1 }", "stop.keep_station_rounds"},
                                    {"emitter_policy { quiet_below_m: 0.1 } stop { keep_station_rounds: 100001 }", "stop.keep_station_rounds"},
                                    {"controller { slot_prior_m: -1 }", "controller.slot_prior_m"},
                                    {"controller { imu_heading_noise_deg: nan }", "controller.imu_heading_noise_deg"},
                                    {"controller { heading_smoothing: 0 }", "controller.heading_smoothing"},
                                    {"controller { heading_smoothing: 1.5 }", "controller.heading_smoothing"},
                                    {"stop { keep_station_rounds: 10 }", "stop.keep_station_rounds"}}) {  // without quiet_below_m
    const auto e = parse_scenario(nine + text + "\n", "bad.textproto", s);
    ASSERT_TRUE(e.has_value()) << text;
    EXPECT_EQ(e->field, field) << text;
  }
  // A file without a size (a device, a pipe) is read only up to the limit: /dev/zero was read for ever.
  const auto endless = load_scenario("/dev/zero", s);
  ASSERT_TRUE(endless.has_value());
  EXPECT_NE(endless->what().find("larger than the limit"), std::string::npos) << endless->what();
}

TEST(ScenarioFile, MissingFileIsAClearError) {
  Scenario s;
  const auto e = load_scenario("/nonexistent/x.textproto", s);
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->what().find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace swarm::scenario
