#pragma once
// Selected entries of the inverse of a sparse symmetric positive definite matrix, from its LDLᵀ
// factor, without forming the inverse: the 2×2 covariance blocks of a network solve's nodes.
//
// With P A Pᵀ = L D Lᵀ (L unit lower triangular), Z = (L D Lᵀ)⁻¹ satisfies, for i ≥ j,
//   Z_ij = δ_ij / D_j − Σ_{k > j, L_kj ≠ 0} Z_ik L_kj
// (Takahashi, Fagan and Chen 1973), and every Z_ik the sum needs lies on the pattern of L: the rows
// of a column of L form a clique of the filled graph. Sweeping the columns from the last one back
// gives Z on that pattern in Σ_j |col_j(L)|² steps, where one dense solve per wanted column costs a
// whole factor's worth each (docs/results/2026-12-22-solver-benchmarks.md).

#include <Eigen/Core>
#include <Eigen/SparseCholesky>

#include <optional>
#include <vector>

namespace swarm::positioning {

// The factor of a matrix whose columns are already in a fill-reducing order (the network solver
// orders them by node, see network.cpp): no permutation of its own. It reads the upper triangle, so
// each factorize() takes the (whole, symmetric) matrix as it is instead of copying its lower
// triangle over (analyzePattern() still copies once: Eigen 3.4 special-cases NaturalOrdering<Index>
// only).
using PreorderedLdlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>>;

class SelectedInverse {
 public:
  // `factor` must have factorised successfully.
  explicit SelectedInverse(const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& factor);
  explicit SelectedInverse(const PreorderedLdlt& factor);

  // (A⁻¹)_{ab} for a pair whose permuted positions share a column of L (or a = b); in particular any
  // two unknowns that appear in one observation. Other pairs are not on the pattern: nullopt (the
  // entry is not known from the pattern; it may or may not be zero).
  [[nodiscard]] std::optional<double> at(int a, int b) const;
  // The 2×2 block at columns c, c+1, when both are on the pattern (a node no observation touches
  // has its two columns unconnected: nullopt).
  [[nodiscard]] std::optional<Eigen::Matrix2d> block(int c) const;

 private:
  // From P A Pᵀ = L D Lᵀ: L's columns, D, and P as original → permuted (empty: the identity).
  void build(const Eigen::SparseMatrix<double>& l, const Eigen::VectorXd& d, const Eigen::VectorXi& perm);
  [[nodiscard]] std::optional<double> z(int i, int j) const;  // permuted indices, i ≥ j
  std::vector<int> perm_;                       // original → permuted
  std::vector<double> diag_;                    // Z_jj
  std::vector<std::vector<std::pair<int, double>>> below_;  // per column j: (i > j, Z_ij), i sorted
};

}  // namespace swarm::positioning
