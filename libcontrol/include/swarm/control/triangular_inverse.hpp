#pragma once
// The inverse of a lower-triangular matrix, for the diagonal of a dense (LLᵀ)⁻¹: the crlb-greedy
// policy's score of a candidate set is Σ trace(σ² M⁻¹) over its drones, from L⁻¹'s column norms.

#include <Eigen/Core>

namespace swarm::control {

// Inverts `l` in place (lower triangle; entries above the diagonal must be zero and stay zero), by
// halves: [A 0; B C]⁻¹ = [A⁻¹ 0; −C⁻¹BA⁻¹ C⁻¹]. n³/6 flops in matrix products, against n³/2 for a
// triangular solve with the identity, which does not know the inverse is triangular.
void invert_lower(Eigen::Ref<Eigen::MatrixXd> l);

}  // namespace swarm::control
