#pragma once
// Liveness for container health checks. A service with a health file ($SWARM_HEALTH_FILE or
// --health-file) rewrites it about once a second from its logic thread (the EventLoop beats while
// it runs); `swarmctl health FILE` says healthy while the file is fresh. A dead process or a stuck
// logic thread leaves the file stale, which is exactly what an orchestrator should restart.

#include <chrono>
#include <string>

namespace swarm::dds::health {

using Clock = std::chrono::steady_clock;
inline constexpr std::chrono::milliseconds kPeriod{1000};

// Starts beating into `path` for `service` (empty path: off); the first beat is due at once.
void enable(const std::string& path, const std::string& service);
// Removes the file (a stopped service is not healthy) and stops beating.
void disable();
// Rewrites the file when a period has passed since the last beat; cheap otherwise.
void beat();
// When the next beat is due (Clock::time_point::max() when off): how long a loop may sleep.
Clock::time_point next_beat();

}  // namespace swarm::dds::health
