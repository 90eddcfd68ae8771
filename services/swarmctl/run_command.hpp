#pragma once
// `swarmctl run SCENARIO`: the mission as cooperating processes, like a launch file. Starts
// swarm-positioning, swarm-formation and the drone agents on a fresh DDS domain with the
// loopback-only profile, scores each round against the simulated truth (sim/ground_truth) and
// prints it as `swarmctl simulate` does. Stops its children on exit and on Ctrl-C.
// With --attach it starts nothing and scores a mission whose services run elsewhere (containers,
// other hosts) on the given domain and profile; start it before the formation's first round.

#include "swarm/recording/compression.hpp"
#include "supervisor.hpp"

#include <chrono>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace swarm::cli {

struct RunOptions {
  std::string scenario_path;
  bool json = false;
  std::optional<int> domain;           // default: a fresh one derived from the pid
  std::string profile;                 // Fast DDS XML; default: $FASTRTPS_DEFAULT_PROFILES_FILE, else deploy/fastdds/loopback.xml
  int drones_per_process = 1;          // 1 = one participant per drone, as on real airframes
  int round_period_ms = 0;
  std::optional<int> timeout_s;        // default: 120 s; keeping station, + the periods 1.5 times over; flying, the plan's duration at the time scale, three times over, + 60 s
  std::string log_dir;                 // the children's logs; default: a new folder under $TMPDIR
  bool type_information = false;
  std::vector<int> anonymous;          // drones that announce without their number
  bool attach = false;                 // score a mission started elsewhere; launch nothing
  std::string record;                  // also record every topic to this MCAP file
  recording::Compression record_compression = recording::Compression::zstd;
  double time_scale = 1.0;             // flying: mission time per real time
  RestartPolicy restart;               // --restart on-failure|never, --max-restarts
  bool secure = false;                 // a throw-away PKI in the log folder, every participant secure
};

// exit_code.hpp: 0 converged (flying: completed), 1 not converged (failed), 2 bad scenario or setup,
// 3 timeout, 4 a service died past the restart limit (or with --restart never), 130 interrupted.
int run_mission(const RunOptions& options, std::ostream& out, std::ostream& err);

// Where the services live: next to the running swarmctl.
std::string executable_dir();
// The shipped loopback profile: deploy/fastdds/loopback.xml of the source tree or share/ of an install.
std::string default_profile();
// deploy/security/make-pki.sh of the source tree or share/ of an install; empty when not found.
std::string pki_script();

}  // namespace swarm::cli
