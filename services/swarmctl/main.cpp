// swarmctl: the one command a SilentSwarm user types.
#include "locate_command.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>

namespace {

int run_locate(const std::string& input) {
  swarm::cli::LocateCommand command;
  std::ifstream file;
  if (!input.empty() && input != "-") {
    file.open(input);
    if (!file) {
      spdlog::error("cannot open input file '{}'", input);
      return 2;
    }
  }
  std::ios::sync_with_stdio(false);
  const auto& counters = command.run(file.is_open() ? static_cast<std::istream&>(file) : std::cin, std::cout);
  std::string codes;
  for (const auto& [code, n] : counters.by_code) codes += fmt::format("{}{} {}", codes.empty() ? "" : ", ", code, n);
  spdlog::info("locate: {} line(s), {} fix(es), {} error(s){}", counters.lines, counters.fixes, counters.errors,
               codes.empty() ? "" : " (" + codes + ")");
  // Every line was answered; the exit status still tells a script whether any of them failed.
  return counters.errors == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  // Logs go to stderr so stdout stays machine-readable.
  spdlog::set_default_logger(spdlog::stderr_color_mt("swarmctl"));
  spdlog::set_pattern("%^[%l]%$ %v");

  CLI::App app{"swarmctl: bearing-only positioning and formation control for silent UAV swarms"};
  app.require_subcommand(1);

  std::string input;
  auto* locate = app.add_subcommand("locate", "Locate receivers from pair angles or bearings (JSON lines in, JSON lines out)");
  locate->add_option("--input,-i", input, "Input file of JSON lines (default: stdin)");

  CLI11_PARSE(app, argc, argv);
  if (*locate) return run_locate(input);
  return 0;
}
