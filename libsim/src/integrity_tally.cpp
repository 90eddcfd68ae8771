#include "swarm/sim/integrity_tally.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::sim {

void IntegrityTally::add(const IntegritySample& s, double alert_limit_m) {
  ++estimates;
  switch (s.state) {
    case positioning::IntegrityState::ok:
      ++ok;
      worst_ok_error_m = std::max(worst_ok_error_m, s.error_m);
      if (s.protection_level_m > 0.0) worst_error_over_pl = std::max(worst_error_over_pl, s.error_m / s.protection_level_m);
      if (s.misleading()) {
        ++misleading;
        if (alert_limit_m > 0.0 && s.error_m >= alert_limit_m) ++hazardous;
      }
      break;
    case positioning::IntegrityState::unavailable: ++unavailable; break;
    case positioning::IntegrityState::alert: ++alerts; break;
  }
}

void IntegrityTally::add(const RoundRecord& r, double alert_limit_m) {
  for (const IntegritySample& s : r.integrity) add(s, alert_limit_m);
}

void IntegrityTally::add(const IntegrityTally& o) {
  estimates += o.estimates;
  ok += o.ok;
  unavailable += o.unavailable;
  alerts += o.alerts;
  misleading += o.misleading;
  hazardous += o.hazardous;
  worst_error_over_pl = std::max(worst_error_over_pl, o.worst_error_over_pl);
  worst_ok_error_m = std::max(worst_ok_error_m, o.worst_ok_error_m);
}

double IntegrityTally::misleading_rate_bound() const {
  if (estimates == 0) return 1.0;
  // The p at which P(X ≤ k | n, p) = 0.05, by bisection on the binomial tail (log space: n up to 1e8).
  const double n = static_cast<double>(estimates), k = static_cast<double>(misleading);
  auto cdf = [&](double p) {
    double sum = 0.0;
    for (long i = 0; i <= misleading; ++i) {
      const double x = static_cast<double>(i);
      sum += std::exp(std::lgamma(n + 1) - std::lgamma(x + 1) - std::lgamma(n - x + 1) + x * std::log(p) + (n - x) * std::log1p(-p));
    }
    return sum;
  };
  if (k >= n) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) > 0.05 ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace swarm::sim
