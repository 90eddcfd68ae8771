#pragma once
// What every service's main shares: the options all of them take (--domain, --log-level,
// --type-information, --health-file), the scenario they load, drone id lists ("1-9", "0,2,5"), and running a
// service object until SIGINT/SIGTERM.

#include "swarm/scenario/scenario.pb.h"

#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

// CLI11 adds seconds of compile to every translation unit that includes it: only the mains do.
namespace CLI {
class App;
class Option;
}

namespace swarm::dds {

struct CommonOptions {
  std::optional<int> domain;
  std::string log_level = "info";
  bool type_information = false;
  std::string health_file;  // default: $SWARM_HEALTH_FILE (health.hpp)
};

void add_common_options(CLI::App& app, CommonOptions& options);
// --security-dir DIR: DDS Security with make-pki.sh's PKI in DIR (sets $SWARM_SECURITY_DIR, which
// every participant of the process reads; participant.hpp). Part of add_common_options.
CLI::Option* add_security_option(CLI::App& app);

// "1-9", "0,2,5", "0-3,7": ascending, unique. Throws std::invalid_argument naming the bad part.
std::vector<int> parse_id_list(const std::string& text);
// The shortest list parse_id_list reads back: "0-99,120,130-139". A drone process names its drones
// with it in its participant's name and user data. Fast DDS 2.9.1 holds participant names in a
// string_255: a process of drones 10..99 named "swarm-drone 10,11,…,99" (over 255 characters) is
// never discovered by its peers; "swarm-drone 10-99" is.
std::string format_id_list(std::vector<int> ids);
// The drones a participant hosts, from its user data "swarm-drone ids=1,2,3"; {} for anything else.
std::vector<int> drone_ids(const std::string& user_data);

// Loads the scenario or throws std::runtime_error with the loader's file:line:col message.
scenario::Scenario load_scenario_or_throw(const std::string& path);
// The scenario file's mission only (scenario::load_mission): a service is never handed the
// simulation's truth, even when pointed at a whole scenario file.
scenario::Mission load_mission_or_throw(const std::string& path);

// Where a signal finds the running service: set() registers how to stop it (and stops it at once if
// a signal came first); clear() before the service object goes.
class StopHook {
 public:
  void set(std::function<void()> stop);
  void clear();
  void fire();

 private:
  std::mutex mutex_;
  std::function<void()> stop_;
  bool fired_ = false;
};

// Sets up logging and the health file, blocks the shutdown signals and runs `body`; SIGINT or
// SIGTERM fire the hook.
// Returns the body's exit code (2 on a setup error, logged).
int run_service(const std::string& name, const CommonOptions& options, const std::function<int(StopHook& stop)>& body);

}  // namespace swarm::dds
