// `swarmctl locate` line handling: docs/cli.md's schema in and out, bad lines answered and counted.
#include "locate_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sstream>
#include <string>
#include <vector>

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

// A line of invalid UTF-8 must not end the stream (echoing the parser's message, which quotes the
// bad bytes, could throw type_error.316). Every line is answered, and every answer is JSON.
TEST(LocateCommand, InvalidUtf8LineIsAnsweredAndTheStreamGoesOn) {
  std::istringstream in(std::string(kFy02) + "\n\xff\xfe\n{\"id\":\"\xc3\x28\"}\n" + kFy02 + "\n");
  std::ostringstream out;
  LocateCommand command;
  const LocateCounters& counters = command.run(in, out);
  std::istringstream lines(out.str());
  std::vector<json> answers;
  for (std::string line; std::getline(lines, line);) answers.push_back(json::parse(line));
  ASSERT_EQ(answers.size(), 4u) << out.str();
  EXPECT_TRUE(answers[0]["ok"].get<bool>());
  EXPECT_EQ(answers[1]["error"]["code"], "invalid_json");
  EXPECT_EQ(answers[2]["error"]["code"], "invalid_json");
  EXPECT_TRUE(answers[3]["ok"].get<bool>());
  EXPECT_EQ(counters.by_code.at("invalid_json"), 2u);
}

// 50,000 nested arrays would overflow the stack (the echoed value is dumped recursively): refused by
// depth before parsing; nesting within the limit still parses.
TEST(LocateCommand, DeepNestingIsRefusedBeforeParsing) {
  LocateCommand command;
  const std::string deep = "{\"id\":" + std::string(50000, '[') + std::string(50000, ']') + "}";
  const json out = run_one(command, deep);
  EXPECT_EQ(out["error"]["code"], "too_deep") << out.dump();
  // Brackets inside strings are not nesting.
  json ok = json::parse(kFy02);
  ok["id"] = std::string(200, '[');
  EXPECT_TRUE(run_one(command, ok.dump())["ok"].get<bool>());
  const std::string at_limit = "{\"id\":" + std::string(LocateCommand::kMaxJsonDepth - 1, '[') +
                               std::string(LocateCommand::kMaxJsonDepth - 1, ']') + "}";
  const json parsed = run_one(command, at_limit)["error"]["code"];
  EXPECT_NE(parsed, "too_deep");
  EXPECT_NE(parsed, "invalid_json") << "parsed, then refused as a request (no measurements)";
}

TEST(LocateCommand, OverlongLineIsAnsweredWithoutKeepingIt) {
  std::istringstream in("{\"id\":\"" + std::string(LocateCommand::kMaxLineBytes + 10, 'x') + "\"}\n" + kFy02 + "\n");
  std::ostringstream out;
  LocateCommand command;
  command.run(in, out);
  std::istringstream lines(out.str());
  std::string first, second;
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_EQ(json::parse(first)["error"]["code"], "line_too_long");
  EXPECT_TRUE(json::parse(second)["ok"].get<bool>());
}

// Defect 7: sigma_rad 1e308 gave ok:true with a covariance of nulls.
TEST(LocateCommand, SigmaAndCoordinatesOutsideTheLimitsAreRefused) {
  LocateCommand command;
  for (const double sigma : {1e308, 0.5, -1.0, 0.0}) {
    json req = json::parse(kFy02);
    req["sigma_rad"] = sigma;
    const json out = run_one(command, req.dump());
    EXPECT_EQ(out["error"]["code"], "invalid_input") << sigma << ": " << out.dump();
  }
  json far = json::parse(kFy02);
  far["emitters"][1]["x"] = 1e300;
  EXPECT_EQ(run_one(command, far.dump())["error"]["code"], "invalid_input");
  json wide = json::parse(kFy02);
  wide["prior"]["radius_m"] = 1e308;
  EXPECT_EQ(run_one(command, wide.dump())["error"]["code"], "invalid_input");
}

}  // namespace
}  // namespace swarm::cli
