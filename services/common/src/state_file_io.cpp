#include "swarm/state/state_file_io.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace swarm::state {
namespace {

[[noreturn]] void os_error(const std::string& path, int err) {
  throw std::runtime_error(fmt::format("state file {}: {}", path, std::strerror(err)));
}

// Only a missing file is absent: any other failure (no permission, a symlink loop) is an error.
bool present(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) return true;
  if (errno == ENOENT || errno == ENOTDIR) return false;
  os_error(path, errno);
}

}  // namespace

bool exists(const std::string& path) { return present(path) || present(path + ".tmp"); }

void remove(const std::string& path) noexcept {
  ::unlink(path.c_str());
  ::unlink((path + ".tmp").c_str());
}

void write_atomically(const std::string& path, const std::string& text, bool durable) {
  const std::string tmp = path + ".tmp";
  // The last save stopped after removing the old file: its complete new one is the state until this
  // one is in place.
  if (!durable && !present(path) && present(tmp) && ::rename(tmp.c_str(), path.c_str()) != 0) os_error(path, errno);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) os_error(tmp, errno);
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      os_error(tmp, err);
    }
    written += static_cast<std::size_t>(n);
  }
  const int synced = !durable || ::fsync(fd) == 0 ? 0 : errno;
  const int closed = ::close(fd) == 0 ? 0 : errno;  // always closed, also when fsync failed
  if (synced || closed) os_error(tmp, synced ? synced : closed);
  if (!durable && ::unlink(path.c_str()) != 0 && errno != ENOENT) os_error(path, errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) os_error(path, errno);
}

nlohmann::json read_object(const std::string& named) {
  const std::string path = !present(named) && present(named + ".tmp") ? named + ".tmp" : named;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) os_error(path, errno);
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw std::runtime_error(fmt::format("state file {}: not a regular file", path));
  }
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      os_error(path, err);
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > kMaxStateFileBytes) {
      ::close(fd);
      throw std::runtime_error(fmt::format("state file {}: larger than {} bytes", path, kMaxStateFileBytes));
    }
  }
  ::close(fd);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("state file {}: not JSON ({})", path, e.what()));
  }
  if (!j.is_object()) throw std::runtime_error(fmt::format("state file {}: not a JSON object", path));
  return j;
}

Fields::Fields(const nlohmann::json& object, std::string path, std::string where)
    : object_(object), path_(std::move(path)), where_(std::move(where)) {
  if (!object_.is_object()) bad("must be an object");
}

void Fields::bad(const std::string& what) const { throw std::runtime_error(fmt::format("state file {}: {} {}", path_, where_, what)); }

double Fields::number(const char* key) const {
  const auto it = object_.find(key);
  if (it == object_.end() || !it->is_number()) bad(fmt::format(".{} must be a number", key));
  const double v = it->get<double>();
  if (!std::isfinite(v)) bad(fmt::format(".{} is not finite", key));
  return v;
}

long long Fields::integer(const char* key, long long lo, long long hi) const {
  const auto it = object_.find(key);
  if (it == object_.end() || !it->is_number_integer()) bad(fmt::format(".{} must be an integer", key));
  const auto v = it->get<long long>();
  if (v < lo || v > hi) bad(fmt::format(".{} = {} is out of range [{}, {}]", key, v, lo, hi));
  return v;
}

void Fields::expect_version(int version) const {
  if (integer("version", 0, kMaxCount) != version) bad(fmt::format(".version must be {}", version));
}

bool Fields::boolean(const char* key) const {
  const auto it = object_.find(key);
  if (it == object_.end() || !it->is_boolean()) bad(fmt::format(".{} must be true or false", key));
  return it->get<bool>();
}

const nlohmann::json& Fields::array(const char* key) const {
  const auto it = object_.find(key);
  if (it == object_.end() || !it->is_array()) bad(fmt::format(".{} must be an array", key));
  return *it;
}

const nlohmann::json& Fields::object(const char* key) const {
  const auto it = object_.find(key);
  if (it == object_.end() || !it->is_object()) bad(fmt::format(".{} must be an object", key));
  return *it;
}

}  // namespace swarm::state
