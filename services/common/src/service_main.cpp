#include "swarm/control/scenario_config.hpp"
#include "swarm/dds/service_main.hpp"

#include "swarm/dds/health.hpp"
#include "swarm/dds/log.hpp"
#include "swarm/dds/shutdown.hpp"
#include "swarm/scenario/scenario_file.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <set>
#include <sstream>
#include <stdexcept>

namespace swarm::dds {

void add_common_options(CLI::App& app, CommonOptions& o) {
  app.add_option("--domain", o.domain, "DDS domain id (default: $SWARM_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error")->capture_default_str();
  app.add_flag("--type-information", o.type_information,
               "announce type objects in discovery (for Fast DDS tools; Cyclone DDS 0.10 then cannot match)");
  if (const char* env = std::getenv("SWARM_HEALTH_FILE")) o.health_file = env;
  app.add_option("--health-file", o.health_file, "rewrite this file every second while healthy (default: $SWARM_HEALTH_FILE)");
  add_security_option(app);
}

CLI::Option* add_security_option(CLI::App& app) {
  return app.add_option_function<std::string>(
         "--security-dir", [](const std::string& dir) { ::setenv("SWARM_SECURITY_DIR", dir.c_str(), 1); },
         "DDS Security: authenticate, check permissions and encrypt with the PKI in DIR (deploy/security/make-pki.sh; default: "
         "$SWARM_SECURITY_DIR, else plain)")
      ->check(CLI::ExistingDirectory);
}

std::vector<int> parse_id_list(const std::string& text) {
  std::set<int> ids;
  std::stringstream in(text);
  std::string part;
  auto number = [&](const std::string& s) {
    std::size_t used = 0;
    int v = -1;
    try {
      v = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != s.size() || v < 0) throw std::invalid_argument(fmt::format("'{}' in drone list '{}' is not a drone number", s, text));
    return v;
  };
  while (std::getline(in, part, ',')) {
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      ids.insert(number(part));
      continue;
    }
    const int a = number(part.substr(0, dash)), b = number(part.substr(dash + 1));
    if (b < a) throw std::invalid_argument(fmt::format("range '{}' in drone list '{}' is empty", part, text));
    for (int k = a; k <= b; ++k) ids.insert(k);
  }
  if (ids.empty()) throw std::invalid_argument("empty drone list");
  return {ids.begin(), ids.end()};
}

std::string format_id_list(std::vector<int> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::string out;
  for (std::size_t k = 0; k < ids.size();) {
    std::size_t end = k;
    while (end + 1 < ids.size() && ids[end + 1] == ids[end] + 1) ++end;
    out += (out.empty() ? "" : ",") + (end == k ? std::to_string(ids[k]) : fmt::format("{}-{}", ids[k], ids[end]));
    k = end + 1;
  }
  return out;
}

std::vector<int> drone_ids(const std::string& user_data) {
  constexpr std::string_view prefix = "swarm-drone ids=";
  if (user_data.rfind(prefix, 0) != 0) return {};
  try {
    return parse_id_list(user_data.substr(prefix.size()));
  } catch (const std::invalid_argument&) {
    return {};
  }
}

scenario::Scenario load_scenario_or_throw(const std::string& path) {
  scenario::Scenario s;
  if (const auto e = control::load_checked_scenario(path, s)) throw std::runtime_error(e->what());
  return s;
}

scenario::Mission load_mission_or_throw(const std::string& path) {
  scenario::Mission m;
  if (const auto e = control::load_checked_mission(path, m)) throw std::runtime_error(e->what());
  return m;
}

void StopHook::set(std::function<void()> stop) {
  std::lock_guard lock(mutex_);
  stop_ = std::move(stop);
  if (fired_ && stop_) stop_();
}

void StopHook::clear() {
  std::lock_guard lock(mutex_);
  stop_ = nullptr;
}

void StopHook::fire() {
  std::lock_guard lock(mutex_);
  fired_ = true;
  if (stop_) stop_();
}

int run_service(const std::string& name, const CommonOptions& options, const std::function<int(StopHook& stop)>& body) {
  block_shutdown_signals();
  init_logging(name, options.log_level);
  StopHook hook;
  try {
    SignalWatcher watcher([&](int sig) {
      spdlog::info("event=signal signal={}", sig == SIGINT ? "SIGINT" : "SIGTERM");
      hook.fire();
    });
    health::enable(options.health_file, name);
    const int rc = body(hook);
    health::disable();
    return rc;
  } catch (const std::exception& e) {
    health::disable();
    spdlog::error("event=fatal error=\"{}\"", e.what());
    return 2;
  }
}

}  // namespace swarm::dds
