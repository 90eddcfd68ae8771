#include "locate_command.hpp"

#include "locate_json.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <istream>
#include <ostream>
#include <streambuf>

namespace swarm::cli {
namespace {

// Answers are always valid UTF-8: bytes of a bad input line echoed in a parser message become U+FFFD
// instead of throwing type_error.316 (which would abort the whole stream).
template <class Json>
std::string to_line(const Json& j) {
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

// Bracket nesting outside strings, stopping at the first level above `limit`. Checked before the
// parser sees the line: nlohmann parses deep input, but dumping or destroying 50,000 levels
// recurses past the stack.
bool nested_deeper_than(std::string_view line, int limit) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (const char c : line) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limit) return true;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return false;
}

enum class LineRead { line, too_long, end };

// std::getline with a bound: a line longer than `max_bytes` is consumed to its newline but not
// kept, so one endless line cannot take the memory of the process.
LineRead read_line(std::istream& in, std::string& line, std::size_t max_bytes) {
  line.clear();
  std::streambuf* buf = in.rdbuf();
  bool any = false, too_long = false;
  for (;;) {
    const auto c = buf->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      if (!any) return LineRead::end;
      break;
    }
    any = true;
    if (c == '\n') break;
    if (line.size() < max_bytes) line.push_back(static_cast<char>(c));
    else too_long = true;
  }
  return too_long ? LineRead::too_long : LineRead::line;
}

}  // namespace

std::string LocateCommand::fail(const nlohmann::json& id, std::string_view code, const std::string& message) {
  ++counters_.errors;
  ++counters_.by_code[std::string(code)];
  return to_line(error_to_json(id, code, message));
}

std::string LocateCommand::process_line(std::string_view line) {
  if (line.find_first_not_of(" \t\r") == std::string_view::npos) return {};
  ++counters_.lines;
  if (line.size() > kMaxLineBytes)
    return fail(nullptr, "line_too_long",
                fmt::format("input line {} has {} bytes, more than the limit of {}", counters_.lines, line.size(), kMaxLineBytes));
  if (nested_deeper_than(line, kMaxJsonDepth))
    return fail(nullptr, "too_deep",
                fmt::format("input line {} nests arrays or objects deeper than the limit of {}", counters_.lines, kMaxJsonDepth));

  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const nlohmann::json::exception& e) {
    return fail(nullptr, "invalid_json", fmt::format("input line {} is not valid JSON: {}", counters_.lines, e.what()));
  }
  const nlohmann::json id = j.is_object() && j.contains("id") ? j["id"] : nlohmann::json();

  const auto request = parse_locate_request(j);
  if (!request) return fail(id, positioning::to_string(request.error().code), request.error().message);
  const auto fix = positioning::locate(*request);
  if (!fix) return fail(id, positioning::to_string(fix.error().code), fix.error().message);
  ++counters_.fixes;
  return to_line(fix_to_json(id, *fix));
}

const LocateCounters& LocateCommand::run(std::istream& in, std::ostream& out) {
  std::string line;
  for (;;) {
    const LineRead read = read_line(in, line, kMaxLineBytes);
    if (read == LineRead::end) break;
    std::string result;
    if (read == LineRead::too_long) {
      ++counters_.lines;
      result = fail(nullptr, "line_too_long",
                    fmt::format("input line {} is longer than the limit of {} bytes", counters_.lines, kMaxLineBytes));
    } else {
      result = process_line(line);
    }
    if (!result.empty()) out << result << '\n' << std::flush;
  }
  return counters_;
}

}  // namespace swarm::cli
