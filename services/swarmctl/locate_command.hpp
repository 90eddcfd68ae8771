#pragma once
// `swarmctl locate`: JSON lines in, JSON lines out. A bad line yields an error line and is counted;
// it never stops the stream.

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <iosfwd>
#include <map>
#include <string>
#include <string_view>

namespace swarm::cli {

struct LocateCounters {
  std::size_t lines = 0;   // non-blank lines read
  std::size_t fixes = 0;
  std::size_t errors = 0;
  std::map<std::string, std::size_t> by_code;  // error code → count
};

class LocateCommand {
 public:
  // Limits of one input line, answered with `line_too_long` / `too_deep` before any parsing.
  static constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;
  static constexpr int kMaxJsonDepth = 64;

  // One input line to one output line (without the newline). Blank lines give an empty string.
  std::string process_line(std::string_view line);

  // Streams every line of `in` to `out`; returns the counters.
  const LocateCounters& run(std::istream& in, std::ostream& out);

  [[nodiscard]] const LocateCounters& counters() const { return counters_; }

 private:
  std::string fail(const nlohmann::json& id, std::string_view code, const std::string& message);

  LocateCounters counters_;
};

}  // namespace swarm::cli
