#include "locate_command.hpp"

#include "locate_json.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <istream>
#include <ostream>

namespace swarm::cli {

std::string LocateCommand::process_line(std::string_view line) {
  if (line.find_first_not_of(" \t\r") == std::string_view::npos) return {};
  ++counters_.lines;
  auto fail = [&](const nlohmann::json& id, std::string_view code, const std::string& message) {
    ++counters_.errors;
    ++counters_.by_code[std::string(code)];
    return error_to_json(id, code, message).dump();
  };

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
  return fix_to_json(id, *fix).dump();
}

const LocateCounters& LocateCommand::run(std::istream& in, std::ostream& out) {
  std::string line;
  while (std::getline(in, line)) {
    const std::string result = process_line(line);
    if (!result.empty()) out << result << '\n' << std::flush;
  }
  return counters_;
}

}  // namespace swarm::cli
