// invert_lower against the product it inverts, across the sizes where it recurses and where not.
#include "swarm/control/triangular_inverse.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace swarm::control {
namespace {

Eigen::MatrixXd random_lower(Eigen::Index n, unsigned seed) {
  std::srand(seed);
  Eigen::MatrixXd m = Eigen::MatrixXd::Random(n, n);
  // Off-diagonal entries of 1/n: a random triangle with O(1) entries is ill-conditioned
  // exponentially in n, and its inverse's rounding would be all the test saw.
  Eigen::MatrixXd l = m.triangularView<Eigen::StrictlyLower>().toDenseMatrix() / static_cast<double>(n);
  l.diagonal() = m.diagonal().cwiseAbs().array() + 1.0;
  return l;
}

TEST(TriangularInverse, TimesTheMatrixIsTheIdentityAndStaysLowerTriangular) {
  for (Eigen::Index n : {1, 2, 7, 24, 25, 50, 116, 201}) {
    const Eigen::MatrixXd l = random_lower(n, static_cast<unsigned>(n));
    Eigen::MatrixXd inverse = l;
    invert_lower(inverse);
    EXPECT_LT((inverse * l - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-13) << "n = " << n;
    EXPECT_EQ(inverse.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().cwiseAbs().maxCoeff(), 0.0) << "n = " << n;
  }
}

TEST(TriangularInverse, ColumnNormsGiveTheDiagonalOfTheSpdInverse) {
  const Eigen::Index n = 60;
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n);
  const Eigen::MatrixXd m = a * a.transpose() + Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd inverse_l = Eigen::LLT<Eigen::MatrixXd>(m).matrixL();
  invert_lower(inverse_l);
  const Eigen::VectorXd diagonal = inverse_l.colwise().squaredNorm().transpose();
  EXPECT_LT((diagonal - m.inverse().diagonal()).cwiseAbs().maxCoeff(), 1e-10);
}

}  // namespace
}  // namespace swarm::control
