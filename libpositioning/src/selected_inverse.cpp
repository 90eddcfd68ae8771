#include "swarm/positioning/selected_inverse.hpp"

#include <algorithm>

namespace swarm::positioning {

SelectedInverse::SelectedInverse(const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& factor) {
  build(factor.matrixL().nestedExpression(), factor.vectorD(), factor.permutationP().indices());
}

SelectedInverse::SelectedInverse(const PreorderedLdlt& factor) {
  build(factor.matrixL().nestedExpression(), factor.vectorD(), factor.permutationP().indices());
}

void SelectedInverse::build(const Eigen::SparseMatrix<double>& l, const Eigen::VectorXd& d, const Eigen::VectorXi& indices) {
  const auto n = static_cast<int>(d.size());
  perm_.resize(n);
  for (int k = 0; k < n; ++k) perm_[k] = indices.size() == n ? indices(k) : k;
  // The strictly lower entries of each column of L, by row.
  std::vector<std::vector<std::pair<int, double>>> lower(n);
  for (int j = 0; j < n; ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it)
      if (it.row() > j) lower[j].emplace_back(static_cast<int>(it.row()), it.value());
    std::sort(lower[j].begin(), lower[j].end());
  }
  diag_.assign(n, 0.0);
  below_.assign(n, {});
  // Σ_k Z_ik L_kj for every row i of column j, by walking the Z columns of the rows k of column j
  // once each (Z_ik with i > k is in Z's column k, with i < k in column i: each pair is met once and
  // serves both), with `where` marking column j's rows: no binary search per pair, dear in the long
  // columns of a window with history (they hold every emitter ever).
  std::vector<int> where(n, -1);
  std::vector<double> acc;
  for (int j = n - 1; j >= 0; --j) {
    const auto& col = lower[j];
    const std::size_t q = col.size();
    for (std::size_t t = 0; t < q; ++t) where[col[t].first] = static_cast<int>(t);
    acc.assign(q, 0.0);
    for (std::size_t t = 0; t < q; ++t) {
      const auto [k, lkj] = col[t];
      acc[t] += diag_[k] * lkj;
      for (const auto& [r, zrk] : below_[k]) {  // on the pattern: see the header
        const int at = where[r];
        if (at < 0) continue;
        acc[at] += zrk * lkj;
        acc[t] += zrk * col[at].second;
      }
    }
    below_[j].reserve(q);
    double sum = 0.0;
    for (std::size_t t = 0; t < q; ++t) {
      below_[j].emplace_back(col[t].first, -acc[t]);
      sum -= acc[t] * col[t].second;
      where[col[t].first] = -1;
    }
    diag_[j] = 1.0 / d(j) - sum;
  }
}

std::optional<double> SelectedInverse::z(int i, int j) const {
  if (i == j) return diag_[j];
  const auto& col = below_[j];
  const auto it = std::lower_bound(col.begin(), col.end(), i, [](const std::pair<int, double>& e, int row) { return e.first < row; });
  if (it == col.end() || it->first != i) return std::nullopt;
  return it->second;
}

std::optional<double> SelectedInverse::at(int a, int b) const {
  const int i = perm_[a], j = perm_[b];
  return i >= j ? z(i, j) : z(j, i);
}

std::optional<Eigen::Matrix2d> SelectedInverse::block(int c) const {
  const auto xx = at(c, c), yy = at(c + 1, c + 1), xy = at(c, c + 1);
  if (!xx || !yy || !xy) return std::nullopt;
  Eigen::Matrix2d m;
  m << *xx, *xy, *xy, *yy;
  return m;
}

}  // namespace swarm::positioning
