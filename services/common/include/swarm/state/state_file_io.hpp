#pragma once
// What every service's state file shares (swarm-formation's mission, swarm-drone's rounds and
// airframes): written atomically, read back with every field checked and named in the error.

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>

namespace swarm::state {

// A state file is small; anything larger is not one (a FIFO or /dev/zero named by mistake).
inline constexpr std::size_t kMaxStateFileBytes = 4 << 20;
// The bound on a state file's counts (rounds, steps, emissions).
inline constexpr long long kMaxCount = 1'000'000'000;

// A killed process leaves the old file or the new one, never a part: written beside it (PATH.tmp)
// and moved into place. `durable` also fsyncs before renaming it over the old one (survives power
// loss too). Not durable, the old file is removed first and the new one renamed to a free name:
// ext4 writes a file renamed over another out to the disk at once (its replace-via-rename
// heuristic, auto_da_alloc), which would make the save a large share of a drone's CPU
// (docs/results/2026-12-22-faults.md, "A drone's state save"). A save stopped between the two
// leaves the new file, complete, at PATH.tmp: exists() and read_object() take it, and the next
// save moves it in first. (After a power loss a non-durable file may be empty or missing: the drone
// then starts afresh.)
// Throws std::runtime_error naming the path and the OS error.
void write_atomically(const std::string& path, const std::string& text, bool durable);

// Whether there is a state file at `path` to resume from (at PATH.tmp too, see write_atomically).
bool exists(const std::string& path);

// Removes the state file at `path` and what a stopped save left beside it, so that nothing resumes
// from them; missing files and failures are ignored (a launcher clearing an earlier run's).
void remove(const std::string& path) noexcept;

// The file's JSON object (PATH.tmp's when PATH is missing). Throws std::runtime_error "state file
// PATH: ..." (unreadable, too large, not JSON, not an object).
nlohmann::json read_object(const std::string& path);

// Checked access to one JSON object's fields; errors name the file and the field's path.
class Fields {
 public:
  Fields(const nlohmann::json& object, std::string path, std::string where);
  [[nodiscard]] double number(const char* key) const;                        // finite
  [[nodiscard]] long long integer(const char* key, long long lo, long long hi) const;
  [[nodiscard]] bool boolean(const char* key) const;
  [[nodiscard]] const nlohmann::json& array(const char* key) const;
  [[nodiscard]] const nlohmann::json& object(const char* key) const;
  [[nodiscard]] bool has(const char* key) const { return object_.contains(key); }
  void expect_version(int version) const;  // .version must be `version`
  [[noreturn]] void bad(const std::string& what) const;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const std::string& where() const { return where_; }

 private:
  const nlohmann::json& object_;
  std::string path_, where_;
};

}  // namespace swarm::state
