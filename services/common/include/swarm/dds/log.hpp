#pragma once
// Structured logs on stderr, one event per line in logfmt: `ts=… level=info service=swarm-drone
// event=round round=3 …`, so tests and operators can grep fields.

#include <spdlog/spdlog.h>

#include <string>

namespace swarm::dds {

// Sets up the default logger for `service`; `level` is an spdlog level name (info, debug, warn...).
void init_logging(const std::string& service, const std::string& level = "info");

}  // namespace swarm::dds
