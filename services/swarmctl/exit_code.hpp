#pragma once
// swarmctl's exit codes, one table for every verb (docs/cli.md "Exit codes"); CLI11's usage errors map to
// `usage` too (its own codes 105-109 said nothing a script could rely on).

namespace swarm::cli {

enum ExitCode : int {
  exit_ok = 0,              // done: converged, every line located, healthy, a whole recording
  exit_failed = 1,          // ran, and the result is a failure: not converged, a line or record bad
  exit_usage = 2,           // refused before any work: options, scenario, limits, unreadable input
  exit_timeout = 3,         // `run`: the mission did not end within --timeout
  exit_service_failed = 4,  // `run`: a service died and the supervisor gave up restarting it
  exit_interrupted = 130,   // SIGINT/SIGTERM: children stopped in order
};

}  // namespace swarm::cli
