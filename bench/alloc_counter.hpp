#pragma once
// Counts heap allocations so benchmarks report memory traffic per operation, not just time.
#include <cstddef>

namespace swarm::bench {
std::size_t allocations();
}
