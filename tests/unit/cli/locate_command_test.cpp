// `swarmctl locate` line handling: the README's schema in and out, bad lines answered and counted.
#include "locate_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>

namespace swarm::cli {
namespace {

using nlohmann::json;

// FY02 at its Table 1 position (74.9623, 63.1241) seen from FY00, FY01, FY04 at their slots.
const char* kFy02 =
    R"({"id":"rx2","emitters":[{"id":0,"x":0,"y":0},{"id":1,"x":100,"y":0},{"id":4,"x":-50,"y":86.60254037844386}],)"
    R"("angles":[{"a":0,"b":1,"rad":1.2485278708644079},{"a":0,"b":4,"rad":0.8855959776300736},)"
    R"({"a":1,"b":4,"rad":2.1341238484944807}],"prior":{"x":76.6,"y":64.3},"sigma_rad":0.001745})";

json run_one(LocateCommand& command, const std::string& line) { return json::parse(command.process_line(line)); }

TEST(LocateCommand, AnswersWithTheDocumentedFields) {
  LocateCommand command;
  const json out = run_one(command, kFy02);
  ASSERT_TRUE(out["ok"].get<bool>()) << out.dump();
  EXPECT_EQ(out["id"], "rx2");
  EXPECT_NEAR(out["x"].get<double>(), 74.9623, 1e-3);
  EXPECT_NEAR(out["y"].get<double>(), 63.1241, 1e-3);
  EXPECT_EQ(out["cov"].size(), 3u);
  EXPECT_GT(out["crlb_rmse_m"].get<double>(), 0.0);
  EXPECT_EQ(out["method"], "ml");
  for (const char* key : {"residual_rad", "iterations", "redundancy"}) EXPECT_TRUE(out.contains(key)) << key;
  EXPECT_FALSE(out.contains("heading_rad")) << "pair angles have no heading";
}

TEST(LocateCommand, MalformedLineIsAnsweredAndTheNextLineStillProcessed) {
  std::istringstream in(std::string("{not json\n") + kFy02 + "\n\n[1,2]\n");
  std::ostringstream out;
  LocateCommand command;
  const LocateCounters& counters = command.run(in, out);
  std::istringstream lines(out.str());
  std::string first, second, third;
  std::getline(lines, first);
  std::getline(lines, second);
  std::getline(lines, third);
  EXPECT_EQ(json::parse(first)["error"]["code"], "invalid_json");
  EXPECT_TRUE(json::parse(second)["ok"].get<bool>());
  EXPECT_EQ(json::parse(third)["error"]["code"], "invalid_input");
  EXPECT_EQ(counters.lines, 3u) << "blank lines are skipped";
  EXPECT_EQ(counters.fixes, 1u);
  EXPECT_EQ(counters.errors, 2u);
  EXPECT_EQ(counters.by_code.at("invalid_json"), 1u);
}

TEST(LocateCommand, ErrorsCarryTheLibraryCodeAndEchoTheId) {
  LocateCommand command;
  json bad = json::parse(kFy02);
  bad["angles"][0]["b"] = 9;
  const json out = run_one(command, bad.dump());
  EXPECT_FALSE(out["ok"].get<bool>());
  EXPECT_EQ(out["id"], "rx2");
  EXPECT_EQ(out["error"]["code"], "unknown_emitter");
  EXPECT_NE(out["error"]["message"].get<std::string>().find("FY09"), std::string::npos);

  bad = json::parse(kFy02);
  bad["angles"][1]["rad"] = "fast";
  EXPECT_EQ(run_one(command, bad.dump())["error"]["code"], "invalid_angle");
  bad["angles"][1]["rad"] = 4.0;
  EXPECT_EQ(run_one(command, bad.dump())["error"]["code"], "invalid_angle");

  bad = json::parse(kFy02);
  bad["emitters"][1]["x"] = nullptr;
  EXPECT_EQ(run_one(command, bad.dump())["error"]["code"], "invalid_input");
  EXPECT_EQ(command.counters().errors, 4u);
}

TEST(LocateCommand, BearingsReportTheHeading) {
  LocateCommand command;
  // FY03 (19.0442, 110.3690), heading 0.35 rad, bearings to FY00, FY01, FY04.
  const json out = run_one(command,
                           R"({"emitters":[{"id":0,"x":0,"y":0},{"id":1,"x":100,"y":0},{"id":4,"x":-50,"y":86.60254037844386}],)"
                           R"("bearings":[{"emitter":0,"rad":-2.0916640605651415},{"emitter":1,"rad":-1.287938353758475},)"
                           R"({"emitter":4,"rad":3.1231099706139265}]})");
  ASSERT_TRUE(out["ok"].get<bool>()) << out.dump();
  EXPECT_NEAR(out["heading_rad"].get<double>(), 0.35, 1e-6);
  EXPECT_NEAR(out["x"].get<double>(), 19.0442, 1e-3);
  EXPECT_EQ(out["method"], "closed_form") << "three bearings, three unknowns: nothing to refine";
  EXPECT_FALSE(out.contains("crlb_rmse_m")) << "no sigma_rad given";
}

TEST(LocateCommand, AnonymousSignalsReportAssignmentAndRunnerUp) {
  LocateCommand command;
  json req = json::parse(kFy02);
  req["angles"][1]["b"] = "s1";
  req["angles"][2]["b"] = "s1";
  req["emitters"].erase(2);  // FY04 is now the anonymous one
  req["candidates"] = json::array();
  for (int k = 3; k <= 9; ++k) {
    const double a = 40.0 * (k - 1) * 3.141592653589793 / 180.0;
    req["candidates"].push_back({{"id", k}, {"x", 100.0 * std::cos(a)}, {"y", 100.0 * std::sin(a)}});
  }
  const json out = run_one(command, req.dump());
  ASSERT_TRUE(out["ok"].get<bool>()) << out.dump();
  EXPECT_EQ(out["assignment"]["s1"], 4);
  ASSERT_TRUE(out.contains("runner_up"));
  EXPECT_NE(out["runner_up"]["assignment"]["s1"], 4);
  EXPECT_TRUE(out.contains("ambiguity_margin"));

  req.erase("prior");
  EXPECT_EQ(run_one(command, req.dump())["error"]["code"], "ambiguous_assignment");
}

TEST(LocateCommand, OptionsSelectTheMethod) {
  LocateCommand command;
  json req = json::parse(kFy02);
  req["options"] = {{"method", "closed_form"}, {"closed_form", "inscribed_circles"}};
  const json out = run_one(command, req.dump());
  ASSERT_TRUE(out["ok"].get<bool>()) << out.dump();
  EXPECT_EQ(out["method"], "closed_form");
  req["options"] = {{"method", "magic"}};
  EXPECT_EQ(run_one(command, req.dump())["error"]["code"], "invalid_input");
}

}  // namespace
}  // namespace swarm::cli
