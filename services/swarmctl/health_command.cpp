#include "health_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <ostream>

namespace swarm::cli {

int run_health(const std::string& path, double max_age_s, std::ostream& out, std::ostream& err) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto written = fs::last_write_time(path, ec);
  if (ec) {
    err << fmt::format("unhealthy: no health file {} ({})\n", path, ec.message());
    return 1;
  }
  const double age_s = std::chrono::duration<double>(fs::file_time_type::clock::now() - written).count();
  if (age_s > max_age_s) {
    err << fmt::format("unhealthy: {} last beat {:.1f} s ago (more than {} s)\n", path, age_s, max_age_s);
    return 1;
  }
  std::string line;
  std::getline(std::ifstream(path) >> std::ws, line);
  out << fmt::format("healthy: {} (beat {:.1f} s ago)\n", line, age_s);
  return 0;
}

}  // namespace swarm::cli
