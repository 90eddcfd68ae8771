#pragma once
// Chi-square distribution: the consistency gate for "do these measurements fit this hypothesis
// within noise". Σ (r/σ)² over m measurements and n parameters is χ² with m - n degrees of freedom.

namespace swarm::positioning {

// P(χ²_k <= x): the regularized lower incomplete gamma P(k/2, x/2).
double chi_square_cdf(double x, int dof);

// x such that P(χ²_k <= x) = probability, for 0 < probability < 1.
double chi_square_quantile(double probability, int dof);

}  // namespace swarm::positioning
