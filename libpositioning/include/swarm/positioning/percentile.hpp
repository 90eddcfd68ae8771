#pragma once
// The one percentile every command, service and benchmark reports ("p95", "p99", medians).

#include <vector>

namespace swarm::positioning {

// The p-quantile (p in [0, 1]) of `values` by linear interpolation between the closest ranks
// (Hyndman and Fan's definition 7, NumPy's default): the sorted values x_0 ≤ … ≤ x_{n-1} at
// position h = p·(n-1), x_⌊h⌋ + (h - ⌊h⌋)(x_⌊h⌋+1 - x_⌊h⌋). p = 0 is the least value, p = 1 the
// greatest, p = 0.5 the median. NaN when `values` is empty.
double percentile(std::vector<double> values, double p);

}  // namespace swarm::positioning
