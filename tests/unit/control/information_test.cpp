// The estimator's history in information form: moving it with odometry and marginalising a drone out
// must keep what it says about the others.
#include "swarm/control/information.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <random>

namespace swarm::control {
namespace {

using positioning::Vec2;

// A random positive definite prior over drones 2, 3, 4 (nodes 0, 1, 2), all coupled.
positioning::InformationPrior random_prior(std::mt19937_64& rng, Eigen::MatrixXd& lambda, Eigen::VectorXd& eta) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd a(6, 6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) a(i, j) = n(rng);
  lambda = a * a.transpose() + Eigen::MatrixXd::Identity(6, 6);
  eta = Eigen::VectorXd(6);
  for (int i = 0; i < 6; ++i) eta(i) = n(rng);
  positioning::InformationPrior p;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p.blocks.push_back({i, j, lambda.block<2, 2>(2 * i, 2 * j)});
  for (int i = 0; i < 3; ++i) p.eta.push_back(eta.segment<2>(2 * i));
  p.measurements = 10;
  return p;
}

// The prior's mean and covariance over `drones`, through a network problem of those nodes.
void moments(const InformationHistory& h, const std::vector<int>& drones, Eigen::VectorXd& mean, Eigen::MatrixXd& cov) {
  std::map<int, int> node;
  for (std::size_t k = 0; k < drones.size(); ++k) node[drones[k]] = static_cast<int>(k);
  const positioning::InformationPrior p = h.to_prior(node, drones.size());
  const int n = 2 * static_cast<int>(drones.size());
  Eigen::MatrixXd lambda = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd eta(n);
  for (const auto& b : p.blocks) lambda.block<2, 2>(2 * b.row, 2 * b.col) = b.value;
  for (std::size_t k = 0; k < drones.size(); ++k) eta.segment<2>(2 * static_cast<int>(k)) = p.eta[k];
  cov = lambda.inverse();
  mean = cov * eta;
}

TEST(InformationHistory, CarryingMovesTheMeanByWhatEachDroneFlew) {
  std::mt19937_64 rng(1);
  Eigen::MatrixXd lambda;
  Eigen::VectorXd eta;
  InformationHistory h;
  h.add(random_prior(rng, lambda, eta), {2, 3, 4}, {{2, Vec2(1, 1)}, {3, Vec2(0, 0)}, {4, Vec2(-2, 5)}});
  Eigen::VectorXd before, after;
  Eigen::MatrixXd cov_before, cov_after;
  moments(h, {2, 3, 4}, before, cov_before);
  h.carry({{2, Vec2(4, 1)}, {3, Vec2(0, -2)}, {4, Vec2(-2, 5)}});
  moments(h, {2, 3, 4}, after, cov_after);
  Eigen::VectorXd flown(6);
  flown << 3, 0, 0, -2, 0, 0;
  EXPECT_LT((after - before - flown).norm(), 1e-9);
  EXPECT_LT((cov_after - cov_before).norm(), 1e-12);
}

TEST(InformationHistory, MarginalisingADroneOutKeepsTheOthersMeanAndCovariance) {
  std::mt19937_64 rng(2);
  Eigen::MatrixXd lambda;
  Eigen::VectorXd eta;
  InformationHistory h;
  h.add(random_prior(rng, lambda, eta), {2, 3, 4});
  Eigen::VectorXd full_mean, kept_mean;
  Eigen::MatrixXd full_cov, kept_cov;
  moments(h, {2, 3, 4}, full_mean, full_cov);
  h.marginalise_out(3);
  EXPECT_FALSE(h.holds(3));
  EXPECT_EQ(h.drones(), (std::vector<int>{2, 4}));
  moments(h, {2, 4}, kept_mean, kept_cov);
  const std::vector<int> idx{0, 1, 4, 5};  // drones 2 and 4 in the full order
  for (int a = 0; a < 4; ++a) {
    EXPECT_NEAR(kept_mean(a), full_mean(idx[a]), 1e-9);
    for (int b = 0; b < 4; ++b) EXPECT_NEAR(kept_cov(a, b), full_cov(idx[a], idx[b]), 1e-9);
  }
  // Carrying without a drone's odometry marginalises it too.
  h.carry({{2, Vec2::Zero()}});
  EXPECT_EQ(h.drones(), (std::vector<int>{2}));
}

// Drift (an unobserved random displacement of every drone held) grows each drone's covariance block by
// its variance and leaves the mean and the cost's minimum where they were.
TEST(InformationHistory, DriftGrowsEachDronesCovarianceByItsVarianceAndKeepsTheMean) {
  std::mt19937_64 rng(3);
  Eigen::MatrixXd lambda;
  Eigen::VectorXd eta;
  InformationHistory h;
  positioning::InformationPrior p = random_prior(rng, lambda, eta);
  // Drones 2 and 4 coupled only through 3 (the fill-in between them must appear).
  std::erase_if(p.blocks, [](const positioning::InformationBlock& b) { return (b.row == 0 && b.col == 2) || (b.row == 2 && b.col == 0); });
  p.constant = 7.0;
  h.add(p, {2, 3, 4});
  Eigen::VectorXd before, after;
  Eigen::MatrixXd cov_before, cov_after;
  moments(h, {2, 3, 4}, before, cov_before);
  const double sigma = 2e-3, variance = 0.04;
  h.add_drift(variance, sigma);
  moments(h, {2, 3, 4}, after, cov_after);
  EXPECT_LT((after - before).norm(), 1e-9 * before.norm());
  const Eigen::MatrixXd grown = cov_before + variance / (sigma * sigma) * Eigen::MatrixXd::Identity(6, 6);
  EXPECT_LT((cov_after - grown).norm(), 1e-9 * grown.norm()) << cov_after << "\n\n" << grown;
  // The minimum of xᵀΛx − 2ηᵀx + c is c − ηᵀΛ⁻¹η: the drift moves nothing, so it stays.
  const positioning::InformationPrior q = h.to_prior({{2, 0}, {3, 1}, {4, 2}}, 3);
  Eigen::MatrixXd l2 = Eigen::MatrixXd::Zero(6, 6);
  Eigen::VectorXd e2(6), e1(6);
  for (const auto& b : q.blocks) l2.block<2, 2>(2 * b.row, 2 * b.col) = b.value;
  for (int k = 0; k < 3; ++k) e2.segment<2>(2 * k) = q.eta[static_cast<std::size_t>(k)];
  Eigen::MatrixXd l1 = Eigen::MatrixXd::Zero(6, 6);
  for (const auto& b : p.blocks) l1.block<2, 2>(2 * b.row, 2 * b.col) = b.value;
  for (int k = 0; k < 3; ++k) e1.segment<2>(2 * k) = p.eta[static_cast<std::size_t>(k)];
  EXPECT_NEAR(q.constant - e2.dot(l2.ldlt().solve(e2)), p.constant - e1.dot(l1.ldlt().solve(e1)), 1e-9);
  EXPECT_EQ(q.measurements, p.measurements + 6);
}

}  // namespace
}  // namespace swarm::control
