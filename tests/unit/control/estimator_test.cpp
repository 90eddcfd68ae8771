// The estimator/controller split the DDS services rely on: estimating in one place and commanding in
// another gives exactly what AdjustmentController::update gives; anonymous signals are resolved.
#include "swarm/control/adjustment.hpp"
#include "swarm/control/estimator.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/sim/mission.hpp"

#include <gtest/gtest.h>

#include <random>

namespace swarm::control {
namespace {

struct Mission {
  scenario::Scenario s;
  Formation formation = Formation::circle(1, 3);
  AdjustmentConfig config;
  std::map<int, sim::Body> bodies;
};

Mission load(const char* name) {
  Mission m;
  EXPECT_FALSE(scenario::load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".textproto", m.s).has_value());
  m.formation = formation_from_spec(m.s.mission().formation());
  m.config = adjustment_config(m.s.mission());
  for (const auto& [id, p] : sim::initial_positions(m.s, m.formation, m.s.simulation().seed())) {
    m.bodies[id].id = id;
    m.bodies[id].position = Eigen::Vector3d(p.x(), p.y(), 0.0);
  }
  return m;
}

TEST(AdjustmentConfig, TheScenarioSaysWhetherTheCandidatesRotate) {
  scenario::Scenario s;
  ASSERT_FALSE(scenario::parse_scenario("mission { formation { circle { radius_m: 100 count: 40 } } }\n", "a.textproto", s).has_value());
  EXPECT_FALSE(adjustment_config(s.mission()).rotate_candidates);
  s.mutable_mission()->mutable_emitter_policy()->set_rotate_candidates(true);
  EXPECT_TRUE(adjustment_config(s.mission()).rotate_candidates);
}

void fly(std::map<int, sim::Body>& bodies, const RoundOutcome& out) {
  for (const MotionCommand& c : out.commands) bodies.at(c.drone).position.head<2>() += c.displacement;
}

TEST(SwarmEstimator, EstimateThenApplyEqualsUpdateRoundByRound) {
  Mission a = load("cumcm-q1-3");
  AdjustmentController together(a.formation, a.config), split(a.formation, a.config);
  SwarmEstimator estimator(a.formation, a.config);
  std::map<int, sim::Body> bodies_b = a.bodies;
  const sim::BearingSensor sensor(sim::sensor_model(a.s));
  std::map<int, Vec2> odometry;
  std::mt19937_64 rng(1);
  for (int round = 1; round <= 4; ++round) {
    const auto ma = sim::measure_round(round, together.schedule(round), a.bodies, sensor, rng);
    auto mb = sim::measure_round(round, split.schedule(round), bodies_b, sensor, rng);
    for (const auto& [id, b] : bodies_b) mb.odometry[id] = odometry.try_emplace(id, Vec2::Zero()).first->second;
    const RoundOutcome oa = together.update(ma);
    const RoundOutcome ob = split.apply(estimator.estimate(mb, split.belief()));
    ASSERT_EQ(oa.commands.size(), ob.commands.size()) << "round " << round;
    for (std::size_t k = 0; k < oa.commands.size(); ++k) {
      EXPECT_EQ(oa.commands[k].drone, ob.commands[k].drone);
      EXPECT_LT((oa.commands[k].displacement - ob.commands[k].displacement).norm(), 1e-12);
      odometry.try_emplace(ob.commands[k].drone, Vec2::Zero()).first->second += ob.commands[k].displacement;
    }
    EXPECT_EQ(oa.converged, ob.converged);
    fly(a.bodies, oa);
    fly(bodies_b, ob);
  }
}

// A drone whose odometry starts again (its agent restarted without its state) reports a jump it did
// not fly. Told so (forget_odometry), the estimator leaves its earlier rounds out of the window and
// locates it where it is; offsetting those rounds by the jump would misplace it.
TEST(SwarmEstimator, ForgottenOdometryKeepsAJumpOutOfTheWindow) {
  for (const bool forget : {true, false}) {
    Mission a = load("cumcm-q1-3");
    AdjustmentController controller(a.formation, a.config);
    SwarmEstimator estimator(a.formation, a.config);
    const sim::BearingSensor sensor(sim::sensor_model(a.s));
    std::mt19937_64 rng(1);
    const int drone = 5;
    double error = 0.0;
    for (int round = 1; round <= 4; ++round) {  // nobody moves
      auto m = sim::measure_round(round, controller.schedule(round), a.bodies, sensor, rng);
      for (const auto& [id, b] : a.bodies) m.odometry[id] = Vec2::Zero();
      if (round == 4) {
        m.odometry[drone] = Vec2(0.04, -0.03);  // what a restarted odometry might read: not flown
        if (forget) estimator.forget_odometry(drone);
      }
      const RoundEstimates out = estimator.estimate(m, controller.belief());
      for (const DroneFix& f : out.fixes)
        if (f.estimate.drone == drone && round == 4) error = (f.estimate.position - a.bodies.at(drone).position.head<2>()).norm();
      (void)controller.apply(out);
    }
    // Noise-free: exact when forgotten. Not forgotten, the 5 cm jump is not caught by the window's
    // consistency fallback and biases the fix (measured 0.046 m): the control that this test can fail.
    if (forget) {
      EXPECT_LT(error, 1e-6);
    } else {
      EXPECT_GT(error, 0.01);
    }
  }
}

TEST(SwarmEstimator, AnonymousSignalIsAssignedAndGivesTheSameFix) {
  Mission a = load("cumcm-q1-3");
  a.config.estimation = Estimation::individual;
  AdjustmentController c(a.formation, a.config);
  SwarmEstimator named(a.formation, a.config), anonymous(a.formation, a.config);
  const sim::BearingSensor sensor(sim::sensor_model(a.s));
  std::mt19937_64 rng(1);
  RoundMeasurements m = sim::measure_round(1, {0, 1, 4}, a.bodies, sensor, rng);
  RoundMeasurements hidden = m;
  hidden.emitters = {0, 1};  // FY04 emits without saying so
  for (auto& r : hidden.receivers)
    for (auto& p : r.angles) {
      if (p.a == positioning::SourceRef{4}) p.a = std::string("s77");
      if (p.b == positioning::SourceRef{4}) p.b = std::string("s77");
    }
  const RoundEstimates en = named.estimate(m, c.belief()), ea = anonymous.estimate(hidden, c.belief());
  ASSERT_EQ(en.fixes.size(), 7u);
  // The listeners were silent, so the hidden signal can only be FY04's: every receiver resolves it.
  EXPECT_TRUE(ea.unlocated.empty());
  ASSERT_EQ(ea.fixes.size(), 7u);
  for (const DroneFix& f : ea.fixes) {
    const auto same = std::find_if(en.fixes.begin(), en.fixes.end(), [&](const DroneFix& g) { return g.estimate.drone == f.estimate.drone; });
    ASSERT_NE(same, en.fixes.end());
    EXPECT_LT((same->estimate.position - f.estimate.position).norm(), 1e-9) << "FY" << f.estimate.drone;
    EXPECT_EQ(f.assignment.at("s77"), 4);
  }
}

TEST(SwarmEstimator, AmbiguousAnonymousReceiversAreSaidSoNeverGuessed) {
  Mission a = load("cumcm-q1-3");
  a.config.estimation = Estimation::individual;
  AdjustmentController c(a.formation, a.config);
  SwarmEstimator anonymous(a.formation, a.config);
  const sim::BearingSensor sensor(sim::sensor_model(a.s));
  std::mt19937_64 rng(1);
  // FY04 emits anonymously and only FY02 and FY03 report: FY04 could be any silent drone.
  RoundMeasurements m = sim::measure_round(1, {0, 1, 4}, a.bodies, sensor, rng);
  std::erase_if(m.receivers, [](const ReceiverMeasurement& r) { return r.receiver != 2 && r.receiver != 3; });
  SwarmEstimator named(a.formation, a.config);
  const RoundEstimates en = named.estimate(m, c.belief());
  m.emitters = {0, 1};
  for (auto& r : m.receivers)
    for (auto& p : r.angles) {
      if (p.a == positioning::SourceRef{4}) p.a = std::string("s77");
      if (p.b == positioning::SourceRef{4}) p.b = std::string("s77");
    }
  const RoundEstimates e = anonymous.estimate(m, c.belief());
  for (const auto& [id, why] : e.unlocated) EXPECT_EQ(why, "ambiguous_assignment") << "FY" << id;
  for (const DroneFix& f : e.fixes) {
    // Decided by enumeration, or located again once another receiver resolved the signal: either
    // way the fix is the one the named measurement gives.
    if (!f.assignment.empty()) {
      EXPECT_EQ(f.assignment.at("s77"), 4) << "a fix that decides must decide right";
    }
    const auto same = std::find_if(en.fixes.begin(), en.fixes.end(), [&](const DroneFix& g) { return g.estimate.drone == f.estimate.drone; });
    ASSERT_NE(same, en.fixes.end());
    EXPECT_LT((same->estimate.position - f.estimate.position).norm(), 1e-9) << "FY" << f.estimate.drone;
  }
  EXPECT_EQ(e.fixes.size() + e.unlocated.size(), 2u);
}

TEST(AdjustmentController, LostDroneIsNeitherScheduledNorAwaited) {
  Mission a = load("cumcm-q1-3");
  AdjustmentController c(a.formation, a.config);
  c.remove_drone(4);
  for (int round = 1; round <= 5; ++round) {
    const auto emitters = c.schedule(round);
    EXPECT_EQ(std::count(emitters.begin(), emitters.end(), 4), 0);
  }
  EXPECT_FALSE(c.belief().count(4));
  c.add_drone(4);
  EXPECT_TRUE(c.belief().count(4));
  EXPECT_LT((c.belief().at(4).position - *a.formation.slot(4)).norm(), 1e-12) << "a late drone is believed on its slot";
}

}  // namespace
}  // namespace swarm::control
