// Cooperative positioning: receivers and untrusted emitters solved jointly, anchored on FY00 and FY01.
#include "contest_geometry.hpp"
#include "swarm/positioning/crlb.hpp"
#include "swarm/positioning/geometry.hpp"
#include "swarm/positioning/network.hpp"

#include <gtest/gtest.h>

#include <random>

namespace swarm::positioning {
namespace {

using testing::deg;
using testing::nominal_slot;
using testing::table1_position;

// Emitters FY00, FY01 (trusted, exact) and FY04, FY07 believed at their slots but truly at their
// Table 1 positions; every other circle drone receives from its Table 1 position.
NetworkProblem contest_round(MeasurementModel model, double sigma, std::mt19937_64* rng) {
  const std::vector<int> emitters{0, 1, 4, 7};
  NetworkProblem net;
  net.model = model;
  net.sigma_rad = sigma > 0 ? sigma : deg(0.1);
  std::vector<Vec2> truth;
  for (int id : emitters) {
    net.emitters.push_back(nominal_slot(id));
    net.anchored.push_back(id == 0 || id == 1);
    truth.push_back(table1_position(id));
  }
  std::normal_distribution<double> noise(0.0, sigma > 0 ? sigma : 1.0);
  for (int rx : {2, 3, 5, 6, 8, 9}) {
    NetworkReceiver r;
    const Problem exact = make_problem(model, truth, table1_position(rx), 0.5);
    r.angles = exact.angles;
    r.bearings = exact.bearings;
    if (rng && sigma > 0) {
      for (auto& a : r.angles) a.rad += noise(*rng);
      for (auto& b : r.bearings) b.rad += noise(*rng);
    }
    r.start = nominal_slot(rx);
    net.receivers.push_back(r);
  }
  return net;
}

TEST(Network, RecoversReceiversAndUntrustedEmittersExactly) {
  for (MeasurementModel model : {MeasurementModel::pair_angles, MeasurementModel::bearings}) {
    const auto sol = solve_network(contest_round(model, 0.0, nullptr));
    ASSERT_TRUE(sol.ok()) << sol.error().message;
    const std::vector<int> rx{2, 3, 5, 6, 8, 9};
    for (std::size_t i = 0; i < rx.size(); ++i)
      EXPECT_LT((sol->receivers[i] - table1_position(rx[i])).norm(), 1e-9) << "FY0" << rx[i];
    EXPECT_LT((sol->emitters[2] - table1_position(4)).norm(), 1e-9) << "FY04 located from the receivers' angles";
    EXPECT_LT((sol->emitters[3] - table1_position(7)).norm(), 1e-9);
    EXPECT_EQ(sol->emitters[1], nominal_slot(1)) << "anchors stay fixed";
  }
}

TEST(Network, NeedsTwoAnchors) {
  NetworkProblem net = contest_round(MeasurementModel::pair_angles, 0.0, nullptr);
  net.anchored[1] = false;
  EXPECT_EQ(solve_network(net).error().code, ErrorCode::too_few_emitters);
}

TEST(Network, CovarianceMatchesTheScatterOfNoisyRounds) {
  // 400 seeded rounds at σ = 0.1°: the reported covariance of an untrusted emitter and of a receiver
  // must match the empirical scatter (within 15 %).
  std::mt19937_64 rng(99);
  const double sigma = deg(0.1);
  double emitter_sq = 0, receiver_sq = 0, emitter_pred = 0, receiver_pred = 0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    const auto sol = solve_network(contest_round(MeasurementModel::pair_angles, sigma, &rng));
    ASSERT_TRUE(sol.ok()) << sol.error().message;
    emitter_sq += (sol->emitters[2] - table1_position(4)).squaredNorm();
    receiver_sq += (sol->receivers[0] - table1_position(2)).squaredNorm();
    emitter_pred += sol->emitter_covariance[2].trace();
    receiver_pred += sol->receiver_covariance[0].trace();
  }
  EXPECT_NEAR(std::sqrt(emitter_sq / emitter_pred), 1.0, 0.15);
  EXPECT_NEAR(std::sqrt(receiver_sq / receiver_pred), 1.0, 0.15);
}

}  // namespace
}  // namespace swarm::positioning
