// swarmctl locate: JSON lines of pair angles or bearings in, one fix (or error) per line out.
#include "command.hpp"
#include "exit_code.hpp"
#include "locate_command.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace swarm::cli {
namespace {

int locate(const std::string& input) {
  LocateCommand command;
  std::ifstream file;
  if (!input.empty() && input != "-") {
    std::error_code ec;
    if (std::filesystem::is_directory(input, ec)) {
      spdlog::error("input '{}' is a directory, not a file of JSON lines", input);
      return exit_usage;
    }
    file.open(input);
    if (!file) {
      spdlog::error("cannot open input file '{}'", input);
      return exit_usage;
    }
  }
  std::ios::sync_with_stdio(false);
  const auto& counters = command.run(file.is_open() ? static_cast<std::istream&>(file) : std::cin, std::cout);
  std::string codes;
  for (const auto& [code, n] : counters.by_code) codes += fmt::format("{}{} {}", codes.empty() ? "" : ", ", code, n);
  spdlog::info("locate: {} line(s), {} fix(es), {} error(s){}", counters.lines, counters.fixes, counters.errors,
               codes.empty() ? "" : " (" + codes + ")");
  // Every line was answered; the exit status still tells a script whether any of them failed.
  return counters.errors == 0 ? exit_ok : exit_failed;
}

}  // namespace

std::vector<Command> add_locate(CLI::App& app) {
  auto input = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("locate", "Locate receivers from pair angles or bearings (JSON lines in, JSON lines out)");
  cmd->add_option("--input,-i", *input, "Input file of JSON lines (default: stdin)");
  return {{cmd, [input] { return locate(*input); }}};
}

}  // namespace swarm::cli
