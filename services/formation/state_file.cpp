#include "state_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace swarm::formation_service {
namespace {

using nlohmann::json;
constexpr int kVersion = 1;

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  throw std::runtime_error(fmt::format("state file {}: {}", path, what));
}

double number(const json& j, const char* key, const std::string& path, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number()) bad(path, fmt::format("{}.{} must be a number", where, key));
  const double v = it->get<double>();
  if (!std::isfinite(v)) bad(path, fmt::format("{}.{} is not finite", where, key));
  return v;
}

int integer(const json& j, const char* key, const std::string& path, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number_integer()) bad(path, fmt::format("{}.{} must be an integer", where, key));
  const auto v = it->get<long long>();
  if (v < -1 || v > 1'000'000'000) bad(path, fmt::format("{}.{} = {} is out of range", where, key, v));
  return static_cast<int>(v);
}

bool boolean(const json& j, const char* key, const std::string& path, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_boolean()) bad(path, fmt::format("{}.{} must be true or false", where, key));
  return it->get<bool>();
}

}  // namespace

void write_state_file(const std::string& path, const control::MissionState& state) {
  json beliefs = json::array();
  for (const auto& [id, b] : state.beliefs)
    beliefs.push_back({{"drone", id},
                       {"x", b.position.x()},
                       {"y", b.position.y()},
                       {"cov", {b.covariance(0, 0), b.covariance(0, 1), b.covariance(1, 1)}},
                       {"trusted", b.trusted},
                       {"last_fix_round", b.last_fix_round},
                       {"last_emit_round", b.last_emit_round},
                       {"emissions", b.emissions},
                       {"last_error_m", std::min(b.last_error_m, 1e300)},
                       {"fine_rounds", b.fine_rounds},
                       {"moved_since_fix", b.moved_since_fix}});
  const json j = {{"version", kVersion},   {"round", state.round},   {"emissions_total", state.emissions_total},
                  {"converged", state.converged}, {"reported", state.reported}, {"lost", state.lost}, {"beliefs", beliefs}};
  const std::string text = j.dump() + "\n";

  // Readers see the old file or the new one, never a part: write beside it, flush to disk, rename.
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("state file {}: {}", tmp, std::strerror(errno)));
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      throw std::runtime_error(fmt::format("state file {}: {}", tmp, std::strerror(err)));
    }
    written += static_cast<std::size_t>(n);
  }
  const int synced = ::fsync(fd) == 0 ? 0 : errno;
  const int closed = ::close(fd) == 0 ? 0 : errno;  // always closed, also when fsync failed
  if (synced || closed) throw std::runtime_error(fmt::format("state file {}: {}", tmp, std::strerror(synced ? synced : closed)));
  if (::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(fmt::format("state file {}: {}", path, std::strerror(errno)));
}

control::MissionState read_state_file(const std::string& path, const control::Formation& formation) {
  std::ifstream in(path);
  if (!in) bad(path, "cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::exception& e) {
    bad(path, fmt::format("not JSON ({})", e.what()));
  }
  if (!j.is_object()) bad(path, "not a JSON object");
  if (integer(j, "version", path, "state") != kVersion) bad(path, fmt::format("version must be {}", kVersion));
  control::MissionState s;
  s.round = integer(j, "round", path, "state");
  s.emissions_total = integer(j, "emissions_total", path, "state");
  if (s.round < 0 || s.emissions_total < 0) bad(path, "round and emissions_total must not be negative");
  s.converged = boolean(j, "converged", path, "state");
  s.reported = boolean(j, "reported", path, "state");
  const auto lost = j.find("lost");
  if (lost == j.end() || !lost->is_array()) bad(path, "lost must be an array of drone numbers");
  for (const json& id : *lost) {
    if (!id.is_number_integer() || !formation.slot(id.get<int>())) bad(path, fmt::format("lost names {}, not a drone of the formation", id.dump()));
    s.lost.insert(id.get<int>());
  }
  const auto beliefs = j.find("beliefs");
  if (beliefs == j.end() || !beliefs->is_array()) bad(path, "beliefs must be an array");
  for (std::size_t i = 0; i < beliefs->size(); ++i) {
    const json& b = (*beliefs)[i];
    const std::string where = fmt::format("beliefs[{}]", i);
    if (!b.is_object()) bad(path, where + " must be an object");
    const int id = integer(b, "drone", path, where);
    if (!formation.slot(id)) bad(path, fmt::format("{}.drone = {} is not a drone of the formation", where, id));
    control::DroneBelief d;
    d.position = {number(b, "x", path, where), number(b, "y", path, where)};
    const auto cov = b.find("cov");
    if (cov == b.end() || !cov->is_array() || cov->size() != 3) bad(path, where + ".cov must be [xx, xy, yy]");
    for (const json& c : *cov)
      if (!c.is_number() || !std::isfinite(c.get<double>())) bad(path, where + ".cov must hold finite numbers");
    d.covariance << (*cov)[0].get<double>(), (*cov)[1].get<double>(), (*cov)[1].get<double>(), (*cov)[2].get<double>();
    d.trusted = boolean(b, "trusted", path, where);
    d.last_fix_round = integer(b, "last_fix_round", path, where);
    d.last_emit_round = integer(b, "last_emit_round", path, where);
    d.emissions = integer(b, "emissions", path, where);
    d.last_error_m = number(b, "last_error_m", path, where);
    d.fine_rounds = integer(b, "fine_rounds", path, where);
    d.moved_since_fix = boolean(b, "moved_since_fix", path, where);
    if (!s.beliefs.emplace(id, d).second) bad(path, fmt::format("{}.drone = {} is listed twice", where, id));
  }
  return s;
}

}  // namespace swarm::formation_service
