#pragma once
// Levenberg-Marquardt's damping schedule and stopping rule, shared by the single-receiver refinement
// (ml.cpp) and the network solver (network.cpp).

#include <algorithm>

namespace swarm::positioning::detail {

class Damping {
 public:
  enum class Next { iterate, converged, give_up };

  [[nodiscard]] double lambda() const { return lambda_; }

  // After a trial step: `improved` if the cost did not increase (the caller then accepts the step),
  // `small_step` if the step was below tolerance. A rejected step that small means we sit at the
  // minimum to rounding.
  Next after(bool improved, bool small_step) {
    if (small_step) return Next::converged;
    if (improved) {
      lambda_ = std::max(lambda_ * 0.1, 1e-12);
      return Next::iterate;
    }
    lambda_ *= 10.0;
    return lambda_ > 1e16 ? Next::give_up : Next::iterate;
  }

 private:
  double lambda_ = 1e-3;
};

}  // namespace swarm::positioning::detail
