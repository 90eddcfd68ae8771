#pragma once
// What the multi-process benchmarks read of their children and their samples.

#include <sys/types.h>

#include "swarm/positioning/percentile.hpp"

#include <vector>

namespace swarm::bench {

struct ProcessUsage {
  double cpu_s = 0.0;   // user + system time so far (/proc/PID/stat)
  double hwm_mb = 0.0;  // peak resident set (VmHWM)
};

// Zeros once the process is gone (reaped).
ProcessUsage usage(pid_t pid);

using positioning::percentile;  // the one definition (percentile.hpp)
// The mean of v; 0 when empty.
double mean(const std::vector<double>& v);

}  // namespace swarm::bench
