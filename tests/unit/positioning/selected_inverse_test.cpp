// Selected inversion (selected_inverse.hpp) against the dense inverse, on sparse SPD matrices shaped
// like a network solve's normal equations: many receivers, each tied to a few shared emitters.
#include "swarm/positioning/selected_inverse.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <gtest/gtest.h>

#include <random>

namespace swarm::positioning {
namespace {

Eigen::SparseMatrix<double> network_like(int receivers, int emitters, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, emitters - 1);
  const int n = 2 * (receivers + emitters);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  // Each receiver observes three emitters: JᵀJ of a few random rows over its and their columns.
  for (int r = 0; r < receivers; ++r) {
    std::vector<int> cols{2 * r, 2 * r + 1};
    for (int k = 0; k < 3; ++k) {
      const int e = receivers + pick(rng);
      cols.push_back(2 * e);
      cols.push_back(2 * e + 1);
    }
    for (int row = 0; row < 4; ++row) {
      Eigen::VectorXd j = Eigen::VectorXd::Zero(n);
      for (int c : cols) j(c) += u(rng);
      dense += j * j.transpose();
    }
  }
  dense += 1e-3 * Eigen::MatrixXd::Identity(n, n);  // positive definite
  return dense.sparseView();
}

// The factor with its own fill-reducing permutation, and the one of a matrix already in order (no
// permutation: what the network solver factorises).
template <class Factor>
void every_entry_matches_the_dense_inverse() {
  for (const auto& [receivers, emitters] : {std::pair{5, 3}, std::pair{40, 6}, std::pair{150, 12}}) {
    const Eigen::SparseMatrix<double> a = network_like(receivers, emitters, static_cast<std::uint64_t>(receivers));
    Factor f(a);
    ASSERT_EQ(f.info(), Eigen::Success);
    const SelectedInverse inv(f);
    const Eigen::MatrixXd want = Eigen::MatrixXd(a).inverse();
    double worst = 0.0;
    int checked = 0;
    for (int k = 0; k < a.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(a, k); it; ++it) {
        const double w = want(it.row(), it.col());
        const auto got = inv.at(static_cast<int>(it.row()), static_cast<int>(it.col()));
        ASSERT_TRUE(got.has_value()) << "an entry of A is on the factor's pattern";
        worst = std::max(worst, std::abs(*got - w) / std::max(1.0, std::abs(w)));
        ++checked;
      }
    EXPECT_LT(worst, 1e-9) << receivers << " receivers";
    EXPECT_EQ(checked, static_cast<int>(a.nonZeros()));
    for (int c = 0; c + 1 < a.cols(); c += 2) {
      const auto b = inv.block(c);
      ASSERT_TRUE(b.has_value()) << "block " << c;
      EXPECT_TRUE(b->isApprox(want.block(c, c, 2, 2), 1e-9)) << "block " << c;
    }
  }
}

TEST(SelectedInverse, EveryEntryOfTheMatrixsPatternMatchesTheDenseInverse) {
  every_entry_matches_the_dense_inverse<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>();
}

TEST(SelectedInverse, APreorderedFactorGivesTheSameEntries) { every_entry_matches_the_dense_inverse<PreorderedLdlt>(); }

TEST(SelectedInverse, AnEntryOffTheFactorsPatternIsNotGuessed) {
  // Two independent 2×2 blocks: nothing ties column 0 to column 3.
  Eigen::MatrixXd d = Eigen::MatrixXd::Identity(4, 4) * 2.0;
  d(0, 1) = d(1, 0) = 0.5;
  d(2, 3) = d(3, 2) = 0.5;
  const Eigen::SparseMatrix<double> a = d.sparseView();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> f(a);
  const SelectedInverse inv(f);
  ASSERT_TRUE(inv.at(0, 1).has_value());
  EXPECT_NEAR(*inv.at(0, 1), d.inverse()(0, 1), 1e-12);
  EXPECT_FALSE(inv.at(0, 3).has_value());
  EXPECT_FALSE(inv.block(1).has_value()) << "columns 1 and 2 are not tied";
}

}  // namespace
}  // namespace swarm::positioning
