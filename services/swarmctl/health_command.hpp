#pragma once
// `swarmctl health FILE`: the container health check. A service beats its health file about once a
// second (swarm/dds/health.hpp); healthy means the file exists and is younger than --max-age.

#include <iosfwd>
#include <string>

namespace swarm::cli {

// 0 healthy (prints the file's line), 1 unhealthy (says why on err).
int run_health(const std::string& path, double max_age_s, std::ostream& out, std::ostream& err);

}  // namespace swarm::cli
