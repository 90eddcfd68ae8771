// Scenario files: the shipped ones load; syntax and semantic errors name file, line and field.
#include "swarm/scenario/scenario_file.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace swarm::scenario {
namespace {

// A mission's text as a scenario file, opened on its first line so that line numbers stay the text's.
std::string mission(const std::string& text) { return "mission { " + text + "\n}\n"; }

TEST(ScenarioFile, ShippedScenariosLoad) {
  for (const char* name : {"cumcm-q1-3", "cumcm-q1-3-outliers", "cumcm-q2-cone", "hexagon", "circle-100", "flight-pid", "flight-circle"}) {
    Scenario s;
    const auto e = load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".textproto", s);
    EXPECT_FALSE(e.has_value()) << (e ? e->what() : "");
    EXPECT_EQ(s.mission().name(), name);
  }
}

TEST(ScenarioFile, TheServicesPartHasNoTruthByType) {
  // The type the services load holds no truth: no initial positions, seed or disturbances, and its
  // noise is the stated noise only.
  const google::protobuf::Descriptor* m = Mission::descriptor();
  for (const char* truth : {"initial", "seed", "disturbance", "simulation"}) EXPECT_EQ(m->FindFieldByName(truth), nullptr) << truth;
  for (int i = 0; i < m->field_count(); ++i) EXPECT_NE(m->field(i)->message_type(), Simulation::descriptor()) << m->field(i)->name();
  const google::protobuf::Descriptor* noise = NoiseModel::descriptor();
  ASSERT_EQ(noise->field_count(), 2);
  EXPECT_NE(noise->FindFieldByName("bearing_sigma_deg"), nullptr);
  EXPECT_NE(noise->FindFieldByName("drift_m"), nullptr);
  // Loading a whole scenario file as a mission keeps the mission as it was and nothing else.
  Scenario s;
  const std::string path = std::string(SWARM_SOURCE_DIR) + "/scenarios/cumcm-q1-3-outliers.textproto";
  ASSERT_FALSE(load_scenario(path, s).has_value());
  ASSERT_TRUE(s.simulation().has_initial());
  EXPECT_GT(s.simulation().disturbance().outlier_fraction(), 0.0) << "the outlier model is the simulation's";
  Mission loaded;
  ASSERT_FALSE(load_mission(path, loaded).has_value());
  EXPECT_EQ(loaded.SerializeAsString(), s.mission().SerializeAsString());
  EXPECT_EQ(loaded.noise().bearing_sigma_deg(), 0.1);
  // A bad simulation part still refuses the file: a mission is never taken from a scenario that
  // does not load.
  Mission refused;
  const std::string bad = ::testing::TempDir() + "bad-simulation.textproto";
  std::ofstream(bad) << mission("formation { hexagon {} }") << "simulation { disturbance { outlier_fraction: 0.9 } }\n";
  const auto e = load_mission(bad, refused);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "simulation.disturbance.outlier_fraction");
}

// The large swarm's candidates rotate only when the scenario says so, and the services' part keeps it.
TEST(ScenarioFile, RotatingCandidatesIsTheScenariosChoiceAndTheServicesSeeIt) {
  Scenario s;
  ASSERT_FALSE(parse_scenario(mission("formation { circle { radius_m: 100 count: 40 } }"), "a.textproto", s).has_value());
  EXPECT_FALSE(s.mission().emitter_policy().rotate_candidates());
  ASSERT_FALSE(
      parse_scenario(mission("formation { circle { radius_m: 100 count: 40 } }\nemitter_policy { rotate_candidates: true }"), "b.textproto", s).has_value());
  EXPECT_TRUE(s.mission().emitter_policy().rotate_candidates()) << "a mission field: the services see it";
}

TEST(ScenarioFile, SyntaxErrorNamesFileLineAndColumn) {
  Scenario s;
  const auto e = parse_scenario(mission("name: \"x\"\nformation { circle { radius_m: 100 }\nstop { tolerance_m: }\n"), "bad.textproto", s);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file, "bad.textproto");
  EXPECT_EQ(e->line, 3);
  EXPECT_GT(e->column, 0);
  EXPECT_NE(e->what().find("bad.textproto:3:"), std::string::npos) << e->what();
}

TEST(ScenarioFile, UnknownFieldIsASyntaxErrorWithItsLine) {
  Scenario s;
  const auto e = parse_scenario(mission("formation { circle { radius_m: 100 } }\nnoise { sigma: 3 }\n"), "f.textproto", s);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->line, 2);
  EXPECT_NE(e->message.find("sigma"), std::string::npos) << e->message;
}

TEST(ScenarioFile, SemanticErrorNamesTheFieldAndWhereItWasWritten) {
  Scenario s;
  const auto e = parse_scenario(mission("name: \"x\"\n\nformation {\n  circle {\n    radius_m: -5\n  }\n}\n"), "neg.textproto", s);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "mission.formation.circle.radius_m");
  EXPECT_EQ(e->line, 5);
  EXPECT_NE(e->what().find("neg.textproto:5:"), std::string::npos) << e->what();
}

TEST(ScenarioFile, InitialPositionOfAnUnknownDroneIsRejectedAtItsLine) {
  Scenario s;
  const auto e = parse_scenario(
      "mission { formation { circle { count: 9 } } }\nsimulation { initial {\n  drone { id: 3 polar { rho_m: 100 theta_deg: 80 } }\n  drone { id: 12 polar { rho_m: 1 theta_deg: 0 } }\n} }\n",
      "ids.textproto", s);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "simulation.initial.drone[1].id");
  EXPECT_EQ(e->line, 4);
}

TEST(ScenarioFile, TooManyEmittersAndMissingFormationAreRejected) {
  Scenario s;
  EXPECT_EQ(parse_scenario(mission("name: \"x\"\n"), "none.textproto", s)->field, "mission.formation");
  const auto e = parse_scenario(mission("formation { hexagon {} }\nemitter_policy { max_emitters: 6 }\n"), "k.textproto", s);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "mission.emitter_policy.max_emitters");
  EXPECT_EQ(e->line, 2);
}

// Limits are refused at load, before any work, with the field named: without them a huge circle
// exhausts memory, huge counts of drones or slots run long in silence, and huge radii print null
// errors.
TEST(ScenarioFile, LimitsAreEnforcedBeforeAnyWork) {
  Scenario s;
  for (const char* count : {"2147483647", "100000", "1024"}) {
    const auto e = parse_scenario(mission(fmt::format("formation {{ circle {{ radius_m: 100 count: {} }} }}", count)), "big.textproto", s);
    ASSERT_TRUE(e.has_value()) << count;
    EXPECT_EQ(e->field, "mission.formation.circle.count") << count;
  }
  EXPECT_FALSE(parse_scenario(mission("formation { circle { radius_m: 100 count: 1023 } }\nemitter_policy { max_emitters: 3 }\n"), "max.textproto", s))
      << "1024 drones (the IDL's MAX_DRONES) are allowed";
  const auto radius = parse_scenario(mission("formation { circle { radius_m: 1e308 count: 9 } }\n"), "far.textproto", s);
  ASSERT_TRUE(radius.has_value());
  EXPECT_EQ(radius->field, "mission.formation.circle.radius_m");
  std::string slots = "formation { slots {";
  for (int i = 0; i < 20000; ++i) slots += fmt::format(" slot {{ id: {} x_m: {} y_m: 0 }}", i, i);
  slots += " } }\n";
  const auto many = parse_scenario(mission(slots), "slots.textproto", s);
  ASSERT_TRUE(many.has_value());
  EXPECT_EQ(many->field, "mission.formation.slots");
  const auto huge = parse_scenario(mission("formation { slots { slot { id: 0 x_m: 0 y_m: 0 } slot { id: 1 x_m: 1e300 y_m: 0 } slot { id: 2 x_m: 0 y_m: 5 } } }\n"), "coord.textproto", s);
  ASSERT_TRUE(huge.has_value());
  EXPECT_EQ(huge->field, "mission.formation.slots.slot[1]");
  EXPECT_TRUE(parse_scenario(std::string(kMaxFileBytes + 1, ' '), "blank.textproto", s).has_value());
  const std::string nine = "formation { circle { radius_m: 100 count: 9 } }\n";
  for (const auto& [text, field] : {std::pair{"noise { drift_m: -0.01 }", "mission.noise.drift_m"},
                                    {"noise { drift_m: inf }", "mission.noise.drift_m"},
                                    {"emitter_policy { quiet_below_m: -0.1 }", "mission.emitter_policy.quiet_below_m"},
                                    {"stop { keep_station_rounds: -1 }", "mission.stop.keep_station_rounds"},
                                    {"emitter_policy { quiet_below_m: 0.1 } stop { keep_station_rounds: 100001 }", "mission.stop.keep_station_rounds"},
                                    {"controller { slot_prior_m: -1 }", "mission.controller.slot_prior_m"},
                                    {"controller { imu_heading_noise_deg: nan }", "mission.controller.imu_heading_noise_deg"},
                                    {"controller { heading_smoothing: 0 }", "mission.controller.heading_smoothing"},
                                    {"controller { heading_smoothing: 1.5 }", "mission.controller.heading_smoothing"},
                                    {"stop { keep_station_rounds: 10 }", "mission.stop.keep_station_rounds"}}) {  // without quiet_below_m
    const auto e = parse_scenario(mission(nine + text), "bad.textproto", s);
    ASSERT_TRUE(e.has_value()) << text;
    EXPECT_EQ(e->field, field) << text;
  }
  for (const auto& [text, field] : {std::pair{"disturbance { outlier_fraction: 0.6 }", "simulation.disturbance.outlier_fraction"},
                                    {"disturbance { outlier_fraction: nan }", "simulation.disturbance.outlier_fraction"},
                                    {"disturbance { outlier_deg: -1 }", "simulation.disturbance.outlier_deg"},
                                    {"disturbance { attitude_jitter_deg { yaw: 50 } }", "simulation.disturbance.attitude_jitter_deg.yaw"}}) {
    const auto e = parse_scenario(mission(nine) + "simulation { " + text + " }\n", "bad.textproto", s);
    ASSERT_TRUE(e.has_value()) << text;
    EXPECT_EQ(e->field, field) << text;
  }
  // A file without a size (a device, a pipe) is read only up to the limit: /dev/zero would be read for ever.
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
