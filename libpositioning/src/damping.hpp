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

// Nielsen's schedule (Madsen, Nielsen & Tingleff, "Methods for non-linear least squares problems",
// 2004, eq. 3.16): the damping follows the gain ratio ρ = actual / predicted cost decrease, instead of
// jumping tenfold. In a curved, nearly flat valley (drones near the formation's circle, whose pair
// angles barely change along it) the tenfold schedule alternated accepted and rejected steps and ran
// out of iterations at 1000 drones.
class GainDamping {
 public:
  using Next = Damping::Next;
  explicit GainDamping(double lambda = 1e-3) : lambda_(lambda) {}
  [[nodiscard]] double lambda() const { return lambda_; }
  Next after(bool improved, double rho, bool small_step) {
    if (small_step) return Next::converged;
    if (improved) {
      const double t = 2.0 * std::clamp(rho, 0.0, 1.0) - 1.0;
      lambda_ = std::max(lambda_ * std::max(1.0 / 3.0, 1.0 - t * t * t), 1e-12);
      nu_ = 2.0;
      return Next::iterate;
    }
    lambda_ *= nu_;
    nu_ *= 2.0;
    return lambda_ > 1e16 ? Next::give_up : Next::iterate;
  }

 private:
  double lambda_;
  double nu_ = 2.0;
};

}  // namespace swarm::positioning::detail
