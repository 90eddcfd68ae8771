#include "swarm/positioning/chi_square.hpp"

#include <array>
#include <cmath>
#include <cstddef>

namespace swarm::positioning {
namespace {

// Regularized lower incomplete gamma P(a, x): power series below a + 1, Lentz continued fraction for
// the upper tail above it (both converge fast in their own range).
double lower_gamma_p(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 500; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return std::exp(log_prefix) * sum;
  }
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 500; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

}  // namespace

double chi_square_cdf(double x, int dof) { return lower_gamma_p(0.5 * dof, 0.5 * x); }

double chi_square_quantile(double probability, int dof) {
  // A bisection evaluates the incomplete gamma some forty times, and callers (every fix's gate,
  // every window check) ask for the same few (probability, dof) pairs: remember the last few.
  struct Entry {
    double probability = -1.0;
    int dof = -1;
    double value = 0.0;
  };
  thread_local std::array<Entry, 8> cache{};
  thread_local std::size_t next = 0;
  for (const Entry& e : cache)
    if (e.dof == dof && e.probability == probability) return e.value;
  double lo = 0.0, hi = dof + 10.0 * std::sqrt(2.0 * dof) + 50.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_cdf(mid, dof) < probability ? lo : hi) = mid;
  }
  const double value = 0.5 * (lo + hi);
  cache[next++ % cache.size()] = Entry{probability, dof, value};
  return value;
}

}  // namespace swarm::positioning
