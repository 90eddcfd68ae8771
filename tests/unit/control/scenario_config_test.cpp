// The control side of a scenario: the emitter policy registry, the check the schema cannot make,
// and the flying controller's tuned defaults.
#include "swarm/control/emitter_policy.hpp"
#include "swarm/control/flight_defaults.hpp"
#include "swarm/control/scenario_config.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace swarm::control {
namespace {

const std::string kScenarios = std::string(SWARM_SOURCE_DIR) + "/scenarios/";

scenario::Scenario load(const std::string& name) {
  scenario::Scenario s;
  const auto e = load_checked_scenario(kScenarios + name + ".textproto", s);
  EXPECT_FALSE(e.has_value()) << (e ? e->what() : "");
  return s;
}

TEST(PolicyRegistry, EveryPolicyHasOneNameASummaryAndBuilds) {
  std::set<std::string> names;
  const Formation f = Formation::hexagon(50);
  SwarmBelief everyone;
  for (const Slot& slot : f.slots()) {
    everyone[slot.id].position = slot.position;
    everyone[slot.id].trusted = slot.id == f.origin_id() || slot.id == f.axis_id();
    everyone[slot.id].covariance = Eigen::Matrix2d::Identity() * (everyone[slot.id].trusted ? 0.0 : 1.0);
  }
  for (const PolicyRegistration& p : emitter_policies()) {
    EXPECT_TRUE(names.insert(std::string(p.name)).second) << p.name << " registered twice";
    EXPECT_FALSE(p.summary.empty()) << p.name;
    const auto policy = make_emitter_policy(p.name, f, {});
    ASSERT_NE(policy, nullptr);
    EXPECT_EQ(std::string(policy->name()), std::string(p.name)) << "the policy answers to its registered name";
    const std::vector<int> emitters = policy->select(1, everyone);
    ASSERT_EQ(emitters.size(), 4u) << p.name << ": the origin and three others by default";
    EXPECT_EQ(emitters.front(), f.origin_id()) << p.name << ": the origin drone emits first";
  }
  EXPECT_TRUE(names.count("crlb-greedy") && names.count("fixed-schedule"));
  EXPECT_EQ(find_emitter_policy("no-such-policy"), nullptr);
  EXPECT_THROW(make_emitter_policy("no-such-policy", f, {}), std::invalid_argument);
}

TEST(ScenarioCheck, AnUnknownPolicyIsRefusedNamingTheRegisteredOnes) {
  scenario::Scenario s = load("hexagon");
  s.mutable_mission()->mutable_emitter_policy()->set_name("crlb_greedy");
  const auto e = check_mission(s.mission(), "x.textproto");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->field, "mission.emitter_policy.name");
  EXPECT_NE(e->what().find("x.textproto"), std::string::npos);
  EXPECT_NE(e->what().find("\"crlb_greedy\""), std::string::npos);
  EXPECT_NE(e->what().find(emitter_policy_names()), std::string::npos);
  // The loader refuses it too (the services and every command load through it).
  scenario::Scenario parsed;
  const auto loaded = parse_checked_scenario("mission { formation { hexagon {} } emitter_policy { name: \"greedy\" } }", "y.textproto", parsed);
  ASSERT_TRUE(loaded.has_value());
  EXPECT_EQ(loaded->field, "mission.emitter_policy.name");
  // Every registered policy flies, so a flight with either passes.
  for (const PolicyRegistration& p : emitter_policies()) {
    scenario::Scenario flight = load("flight-pid");
    flight.mutable_mission()->mutable_emitter_policy()->set_name(std::string(p.name));
    EXPECT_EQ(p.flies, !check_mission(flight.mission(), "f.textproto").has_value()) << p.name;
  }
}

void expect_same(const PidGains& a, const PidGains& b) {
  EXPECT_EQ(a.kp, b.kp);
  EXPECT_EQ(a.ki, b.ki);
  EXPECT_EQ(a.kd, b.kd);
  EXPECT_EQ(a.integral_limit, b.integral_limit);
  EXPECT_EQ(a.output_limit, b.output_limit);
}
void expect_same(const ErrorWeights& a, const ErrorWeights& b) {
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.rate, b.rate);
  EXPECT_EQ(a.offset, b.offset);
}

TEST(FlightDefaults, AControllerWithoutGainsFliesTheTunedOnesFlightPidSpellsOut) {
  const scenario::Mission tuned = load("flight-pid").mission();
  scenario::Mission bare = tuned;
  // Only what describes the aircraft and its start is left: the controller's own values go.
  scenario::Controller c;
  c.set_correction(true);
  c.set_slot_prior_m(tuned.controller().slot_prior_m());
  c.set_imu_heading_noise_deg(tuned.controller().imu_heading_noise_deg());
  *bare.mutable_controller() = c;
  const FlightGains a = flight_gains(tuned), b = flight_gains(bare);
  expect_same(a.speed, b.speed);
  expect_same(a.speed_error, b.speed_error);
  expect_same(a.heading, b.heading);
  expect_same(a.heading_error, b.heading_error);
  EXPECT_EQ(a.dead_reckoning_noise_m, b.dead_reckoning_noise_m);
  EXPECT_EQ(a.fix_noise_floor_m, b.fix_noise_floor_m);
  EXPECT_EQ(a.correct_below_m, b.correct_below_m);
  EXPECT_EQ(a.heading_smoothing, b.heading_smoothing);
  EXPECT_GT(b.speed.kp, 0.0) << "not a zero gain: the follower is corrected";
  // A block that is given is flown as given, not merged with the defaults.
  scenario::Mission own = bare;
  own.mutable_controller()->mutable_speed_pid()->set_kp(0.5);
  const FlightGains g = flight_gains(own);
  EXPECT_EQ(g.speed.kp, 0.5);
  EXPECT_EQ(g.speed.ki, 0.0);
  expect_same(g.heading, b.heading);
}

}  // namespace
}  // namespace swarm::control
