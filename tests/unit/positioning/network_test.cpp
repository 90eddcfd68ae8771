// Cooperative positioning: receivers and untrusted emitters solved jointly, anchored on FY00 and FY01,
// over one or several rounds.
#include "contest_geometry.hpp"
#include "swarm/positioning/geometry.hpp"
#include "swarm/positioning/network.hpp"

#include <Eigen/LU>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace swarm::positioning {
namespace {

using testing::deg;
using testing::nominal_slot;
using testing::table1_position;

// Nodes FY00..FY09 started at their slots, FY00 and FY01 anchored.
NetworkProblem swarm_at_slots(MeasurementModel model) {
  NetworkProblem net;
  net.model = model;
  for (int k = 0; k <= 9; ++k) {
    net.nodes.push_back(nominal_slot(k));
    net.anchored.push_back(k <= 1);
  }
  return net;
}

// Adds one round: `emitters` emit from `truth`, every other drone measures, optional noise; `moved`
// is what each drone has flown since (its position then = now - moved).
void add_round(NetworkProblem& net, const std::vector<int>& emitters, const std::vector<Vec2>& truth, double sigma = 0.0,
               std::mt19937_64* rng = nullptr, const std::vector<Vec2>& moved = {}) {
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  auto then = [&](int k) { return Vec2(truth[k] - (moved.empty() ? Vec2::Zero() : moved[k])); };
  std::vector<Vec2> e;
  for (int id : emitters) e.push_back(then(id));
  for (int rx = 0; rx <= 9; ++rx) {
    if (std::find(emitters.begin(), emitters.end(), rx) != emitters.end()) continue;
    const Problem exact = make_problem(net.model, e, then(rx), 0.4);
    NetworkObservation ob;
    ob.receiver = rx;
    ob.receiver_offset = moved.empty() ? Vec2::Zero() : Vec2(-moved[rx]);
    for (int id : emitters) {
      ob.emitters.push_back(id);
      ob.emitter_offsets.push_back(moved.empty() ? Vec2::Zero() : Vec2(-moved[id]));
    }
    ob.angles = exact.angles;
    ob.bearings = exact.bearings;
    if (rng && sigma > 0) {
      for (auto& a : ob.angles) a.rad += noise(*rng);
      for (auto& b : ob.bearings) b.rad += noise(*rng);
    }
    net.observations.push_back(ob);
  }
}

std::vector<Vec2> table1() {
  std::vector<Vec2> t;
  for (int k = 0; k <= 9; ++k) t.push_back(table1_position(k));
  return t;
}

TEST(Network, OneRoundRecoversReceiversAndUntrustedEmittersExactly) {
  for (MeasurementModel model : {MeasurementModel::pair_angles, MeasurementModel::bearings}) {
    NetworkProblem net = swarm_at_slots(model);
    add_round(net, {0, 1, 4, 7}, table1());
    const auto sol = solve_network(net);
    ASSERT_TRUE(sol.ok()) << sol.error().message;
    for (int k = 0; k <= 9; ++k) {
      EXPECT_TRUE(sol->determined[k]) << "FY0" << k;
      EXPECT_LT((sol->nodes[k] - table1_position(k)).norm(), 1e-9) << "FY0" << k;
    }
  }
}

// A belief that no observation of the window touches (a drone killed mid-mission) has its two
// columns tied by nothing, off the factor's pattern for the selected inverse. It is undetermined;
// the solve and the others are not hurt.
TEST(Network, ANodeNoObservationTouchesIsUndeterminedAndHurtsNobody) {
  for (MeasurementModel model : {MeasurementModel::pair_angles, MeasurementModel::bearings}) {
    NetworkProblem net = swarm_at_slots(model);
    add_round(net, {0, 1, 4, 7}, table1());
    std::erase_if(net.observations, [](const NetworkObservation& ob) { return ob.receiver == 6; });
    const auto sol = solve_network(net);
    ASSERT_TRUE(sol.ok()) << sol.error().message;
    EXPECT_FALSE(sol->determined[6]);
    for (int k = 0; k <= 9; ++k) {
      if (k == 6) continue;
      EXPECT_TRUE(sol->determined[k]) << "FY0" << k;
      EXPECT_LT((sol->nodes[k] - table1_position(k)).norm(), 1e-9) << "FY0" << k;
      if (k > 1) {
        EXPECT_TRUE(sol->covariance[k].allFinite()) << "FY0" << k;
      }
    }
  }
}

TEST(Network, NeedsTwoAnchors) {
  NetworkProblem net = swarm_at_slots(MeasurementModel::pair_angles);
  add_round(net, {0, 1, 4, 7}, table1());
  net.anchored[1] = false;
  EXPECT_EQ(solve_network(net).error().code, ErrorCode::too_few_emitters);
}

// A measurement naming an emitter the observation does not list would be read past the end of its
// emitters: refused, both models.
TEST(Network, AMeasurementNamingAnUnlistedEmitterIsRefused) {
  for (MeasurementModel model : {MeasurementModel::pair_angles, MeasurementModel::bearings}) {
    NetworkProblem net = swarm_at_slots(model);
    add_round(net, {0, 1, 4, 7}, table1());
    if (model == MeasurementModel::pair_angles) net.observations[0].angles[0].b = 4;  // 4 emitters: indices 0..3
    else net.observations[0].bearings[0].emitter = 4;
    const auto sol = solve_network(net);
    ASSERT_FALSE(sol.ok());
    EXPECT_EQ(sol.error().code, ErrorCode::invalid_input) << sol.error().message;
  }
}

TEST(Network, AConvergedCircleLeavesOneRoundUndetermined) {
  // Every drone on its slot: all untrusted drones lie on one circle through FY01 around FY00, and the
  // angles of one round leave a two-parameter family free.
  std::vector<Vec2> slots;
  for (int k = 0; k <= 9; ++k) slots.push_back(nominal_slot(k));
  NetworkProblem net = swarm_at_slots(MeasurementModel::pair_angles);
  add_round(net, {0, 1, 2, 8}, slots);
  const auto bound = network_crlb(net);
  ASSERT_TRUE(bound.ok());
  int undetermined = 0;
  for (int k = 2; k <= 9; ++k) undetermined += bound->determined[k] ? 0 : 1;
  EXPECT_GT(undetermined, 0);
}

TEST(Network, TwoRoundsWithMotionBetweenThemDetermineEveryone) {
  // Round 1 from Table 1 positions, then every drone flies a known displacement towards its slot
  // (stopping short), then round 2 with other emitters. The two rounds together fix everyone.
  std::vector<Vec2> now, moved;
  for (int k = 0; k <= 9; ++k) {
    const Vec2 d = k <= 1 ? Vec2(Vec2::Zero()) : Vec2(0.7 * (nominal_slot(k) - table1_position(k)));
    moved.push_back(d);
    now.push_back(table1_position(k) + d);
  }
  NetworkProblem net = swarm_at_slots(MeasurementModel::pair_angles);
  add_round(net, {0, 1, 4, 7}, now, 0.0, nullptr, moved);
  add_round(net, {0, 1, 3, 6}, now);
  const auto sol = solve_network(net);
  ASSERT_TRUE(sol.ok()) << sol.error().message;
  for (int k = 0; k <= 9; ++k) EXPECT_LT((sol->nodes[k] - now[k]).norm(), 1e-9) << "FY0" << k;
}

TEST(Network, CovarianceMatchesTheScatterOfNoisyRounds) {
  // 400 seeded rounds at σ = 0.1°: the reported covariance of an untrusted emitter and of a receiver
  // must match the empirical scatter (within 15 %).
  std::mt19937_64 rng(99);
  const double sigma = deg(0.1);
  double emitter_sq = 0, receiver_sq = 0, emitter_pred = 0, receiver_pred = 0;
  for (int t = 0; t < 400; ++t) {
    NetworkProblem net = swarm_at_slots(MeasurementModel::pair_angles);
    net.sigma_rad = sigma;
    add_round(net, {0, 1, 4, 7}, table1(), sigma, &rng);
    const auto sol = solve_network(net);
    ASSERT_TRUE(sol.ok()) << sol.error().message;
    emitter_sq += (sol->nodes[4] - table1_position(4)).squaredNorm();
    receiver_sq += (sol->nodes[2] - table1_position(2)).squaredNorm();
    emitter_pred += sol->covariance[4].trace();
    receiver_pred += sol->covariance[2].trace();
  }
  EXPECT_NEAR(std::sqrt(emitter_sq / emitter_pred), 1.0, 0.15);
  EXPECT_NEAR(std::sqrt(receiver_sq / receiver_pred), 1.0, 0.15);
}

// A round folded into an information prior (linearize_network) must say what the round itself says:
// the same fix and covariance as solving both rounds jointly, for pair angles and for bearings (whose
// headings the prior marginalises out).
void expect_marginalised_round_equals_joint_solve(MeasurementModel model) {
  std::mt19937_64 rng(7);
  const double sigma = deg(0.1);
  NetworkProblem joint = swarm_at_slots(model);
  joint.sigma_rad = sigma;
  add_round(joint, {0, 1, 4, 7}, table1(), sigma, &rng);
  add_round(joint, {0, 1, 3, 6}, table1(), sigma, &rng);
  const auto both = solve_network(joint);
  ASSERT_TRUE(both.ok()) << both.error().message;

  NetworkProblem first = joint, second = joint;
  first.observations.resize(8);  // round one: eight receivers
  second.observations.erase(second.observations.begin(), second.observations.begin() + 8);
  const auto lin = linearize_network(first, both->nodes);
  ASSERT_TRUE(lin.ok()) << lin.error().message;
  EXPECT_EQ(lin->measurements, model == MeasurementModel::pair_angles ? 8 * 6 : 8 * 4);
  EXPECT_EQ(lin->parameters, model == MeasurementModel::bearings ? 8 : 0);
  second.information = *lin;
  const auto folded = solve_network(second);
  ASSERT_TRUE(folded.ok()) << folded.error().message;
  EXPECT_EQ(folded->measurements, both->measurements);
  EXPECT_EQ(folded->parameters, both->parameters);
  // Linearised at the joint optimum, the folded cost has the same minimum, value and curvature there
  // (to the solver's convergence: ~1e-6 m here; a wrong η or Schur complement is metres off).
  EXPECT_NEAR(folded->sum_squared, both->sum_squared, 1e-9 * both->sum_squared);
  for (int k = 2; k <= 9; ++k) {
    EXPECT_LT((folded->nodes[k] - both->nodes[k]).norm(), 1e-5) << "FY0" << k;
    EXPECT_LT((folded->covariance[k] - both->covariance[k]).norm(), 1e-6 * both->covariance[k].norm()) << "FY0" << k;
  }
}

TEST(Network, MarginalisedPairAngleRoundEqualsTheJointSolve) { expect_marginalised_round_equals_joint_solve(MeasurementModel::pair_angles); }
TEST(Network, MarginalisedBearingRoundEqualsTheJointSolve) { expect_marginalised_round_equals_joint_solve(MeasurementModel::bearings); }

TEST(Network, InformationPriorNamingAnAnchorOrAMissingNodeIsRefused) {
  NetworkProblem net = swarm_at_slots(MeasurementModel::pair_angles);
  add_round(net, {0, 1, 4, 7}, table1());
  net.information.blocks.push_back({0, 0, Eigen::Matrix2d::Identity()});
  auto r = solve_network(net);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::invalid_input);
  net.information.blocks = {{2, 12, Eigen::Matrix2d::Identity()}};
  r = solve_network(net);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::invalid_input);
  net.information.blocks = {{2, 2, Eigen::Matrix2d::Constant(std::nan(""))}};
  r = solve_network(net);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::invalid_input);
}

TEST(Network, ResidualsNameTheGrossError) {
  std::mt19937_64 rng(3);
  NetworkProblem net = swarm_at_slots(MeasurementModel::pair_angles);
  net.sigma_rad = deg(0.1);
  add_round(net, {0, 1, 4, 7}, table1(), deg(0.1), &rng);
  net.observations[3].angles[2].rad += deg(5.0);
  const auto sol = solve_network(net);
  ASSERT_TRUE(sol.ok()) << sol.error().message;
  const auto r = network_residuals(net, *sol);
  ASSERT_EQ(r.size(), net.observations.size());
  double worst = 0;
  std::size_t wo = 0, wk = 0;
  for (std::size_t o = 0; o < r.size(); ++o)
    for (std::size_t k = 0; k < r[o].size(); ++k)
      if (std::abs(r[o][k]) > worst) {
        worst = std::abs(r[o][k]);
        wo = o;
        wk = k;
      }
  EXPECT_EQ(wo, 3u);
  EXPECT_EQ(wk, 2u);
  EXPECT_GT(worst, 4.0 * deg(0.1));
}

// The protection level's slopes of a joint window against brute force: a small bias planted on each
// measurement in turn, the window solved again; each node's displacement, and each residual of the
// bias's observation (the window is noise-free: the unbiased residuals are zero). A single fault's
// slope is the displacement per σ of shift of its own normalised residual; a pair's the largest
// displacement over the biases that shift neither of theirs by more than σ (searched on the boundary
// of that set). Both are linear in the biases.
TEST(Network, SensitivitiesAreWhatPlantedBiasesDoToEveryNodeAndToTheResiduals) {
  NetworkProblem net = swarm_at_slots(MeasurementModel::pair_angles);
  add_round(net, {0, 1, 4, 7}, table1());
  add_round(net, {0, 2, 5, 8}, table1());
  const auto sol = solve_network(net);
  ASSERT_TRUE(sol.ok()) << sol.error().message;
  const auto sens = network_sensitivities(net, *sol);
  ASSERT_TRUE(sens.ok()) << sens.error().message;
  const double bias = 1e-5, sigma = net.sigma_rad;
  struct Planted {
    std::vector<Vec2> moved;    // per node, per unit of bias
    std::vector<double> shift;  // per measurement of the observation, its residual per unit of bias
  };
  auto plant = [&](std::size_t o, std::size_t k) {
    NetworkProblem planted = net;
    planted.nodes = sol->nodes;
    planted.observations[o].angles[k].rad += bias;
    const auto moved = solve_network(planted);
    EXPECT_TRUE(moved.ok());
    Planted out;
    for (std::size_t i = 0; i < net.nodes.size(); ++i) out.moved.push_back((moved->nodes[i] - sol->nodes[i]) / bias);
    const auto residuals = network_residuals(planted, *moved);  // (kept: a range-for over [o] of a temporary dangles)
    for (double r : residuals[o]) out.shift.push_back(r / bias);
    return out;
  };
  std::vector<double> single(net.nodes.size(), 0.0), brute(net.nodes.size(), 0.0);
  for (std::size_t o = 0; o < net.observations.size(); ++o) {
    std::vector<Planted> alone;
    const std::size_t n = net.observations[o].angles.size();
    for (std::size_t k = 0; k < n; ++k) alone.push_back(plant(o, k));
    // S_kk is the residual of k per unit bias on k; a normalised residual is r / (σ√S_kk).
    auto w = [&](std::size_t at, std::size_t from) { return alone[from].shift[at] / (sigma * std::sqrt(alone[at].shift[at])); };
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t i = 0; i < net.nodes.size(); ++i) single[i] = std::max(single[i], alone[k].moved[i].norm() / std::abs(w(k, k)));
    // A pair's biases whose two normalised-residual shifts lie on the unit square's boundary (its
    // four edges on a grid, corners included): the largest move of each node among them.
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        Eigen::Matrix2d shifts;
        shifts << w(j, j), w(j, k), w(k, j), w(k, k);
        const Eigen::Matrix2d to_bias = shifts.inverse();
        constexpr int kSteps = 400;
        for (int t = 0; t <= kSteps; ++t) {
          const double u = -1.0 + 2.0 * t / kSteps;
          for (const Eigen::Vector2d& g : {Eigen::Vector2d(1.0, u), Eigen::Vector2d(-1.0, u), Eigen::Vector2d(u, 1.0), Eigen::Vector2d(u, -1.0)}) {
            const Eigen::Vector2d f = to_bias * g;
            for (std::size_t i = 0; i < net.nodes.size(); ++i) brute[i] = std::max(brute[i], (f(0) * alone[j].moved[i] + f(1) * alone[k].moved[i]).norm());
          }
        }
      }
  }
  for (std::size_t i = 2; i < net.nodes.size(); ++i) {
    EXPECT_NEAR((*sens)[i].max_slope_m, brute[i], 2e-3 * brute[i]) << "FY0" << i;
    EXPECT_GT(brute[i], single[i]) << "FY0" << i;  // the pairs are what sets the level
  }
  EXPECT_EQ((*sens)[5].measurements, 72);
}

}  // namespace
}  // namespace swarm::positioning
