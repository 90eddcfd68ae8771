#pragma once
// Discrete PID of seed eq. (22): R(t) = k_p e(t) + k_i Σ e(n) + k_d [e(t) - e(t-1)], with the integral
// clamped (anti-windup) and the output limited. Seed eqs. (23) and (26) build its error signals.

namespace swarm::control {

struct PidGains {
  double kp = 0.0;
  double ki = 0.0;
  double kd = 0.0;
  double integral_limit = 1e9;  // |Σ e| never exceeds this: no windup while the output saturates
  double output_limit = 1e9;
};

class DiscretePid {
 public:
  explicit DiscretePid(PidGains gains) : gains_(gains) {}

  // One step on error e(t).
  double update(double error);
  void reset();

  [[nodiscard]] double integral() const { return integral_; }

 private:
  PidGains gains_;
  double integral_ = 0.0;
  double previous_ = 0.0;
  bool first_ = true;
};

// Seed eq. (23): e(t) = I_x (x_slot - x̂) + I_v (v_leader,x - v_follower,x) + E_i, and eq. (26):
// e'(t) = I_y (y_slot - ŷ) + I_ρ Δρ + H_i with Δρ = ρ_leader - ρ_follower (eq. (25)).
struct ErrorWeights {
  double position = 1.0;  // I_x or I_y
  double rate = 0.0;      // I_v or I_ρ
  double offset = 0.0;    // E_i or H_i
};

inline double weighted_error(const ErrorWeights& w, double position_error, double rate_error) {
  return w.position * position_error + w.rate * rate_error + w.offset;
}

}  // namespace swarm::control
