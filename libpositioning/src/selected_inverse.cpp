#include "swarm/positioning/selected_inverse.hpp"

#include <algorithm>
#include <stdexcept>

namespace swarm::positioning {

SelectedInverse::SelectedInverse(const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& factor) {
  const Eigen::SparseMatrix<double>& l = factor.matrixL().nestedExpression();
  const Eigen::VectorXd& d = factor.vectorD();
  const auto n = static_cast<int>(d.size());
  perm_.resize(n);
  const auto& indices = factor.permutationP().indices();
  for (int k = 0; k < n; ++k) perm_[k] = indices(k);
  // The strictly lower entries of each column of L, by row.
  std::vector<std::vector<std::pair<int, double>>> lower(n);
  for (int j = 0; j < n; ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it)
      if (it.row() > j) lower[j].emplace_back(static_cast<int>(it.row()), it.value());
    std::sort(lower[j].begin(), lower[j].end());
  }
  diag_.assign(n, 0.0);
  below_.assign(n, {});
  for (int j = n - 1; j >= 0; --j) {
    const auto& col = lower[j];
    below_[j].reserve(col.size());
    for (const auto& [i, unused] : col) {
      double sum = 0.0;
      for (const auto& [k, lkj] : col) sum += (i >= k ? z(i, k) : z(k, i)) * lkj;
      below_[j].emplace_back(i, -sum);
    }
    double sum = 0.0;
    for (std::size_t q = 0; q < col.size(); ++q) sum += below_[j][q].second * col[q].second;
    diag_[j] = 1.0 / d(j) - sum;
  }
}

double SelectedInverse::z(int i, int j) const {
  if (i == j) return diag_[j];
  const auto& col = below_[j];
  const auto it = std::lower_bound(col.begin(), col.end(), i, [](const std::pair<int, double>& e, int row) { return e.first < row; });
  if (it == col.end() || it->first != i) throw std::out_of_range("selected inverse: entry not on the factor's pattern");
  return it->second;
}

double SelectedInverse::at(int a, int b) const {
  const int i = perm_[a], j = perm_[b];
  return i >= j ? z(i, j) : z(j, i);
}

Eigen::Matrix2d SelectedInverse::block(int c) const {
  Eigen::Matrix2d m;
  m(0, 0) = at(c, c);
  m(1, 1) = at(c + 1, c + 1);
  m(0, 1) = m(1, 0) = at(c, c + 1);
  return m;
}

}  // namespace swarm::positioning
