// `swarmctl locate` throughput in lines/s, against the baseline of only parsing and printing the same
// JSON (what the stream would cost with a free solver).
#include "alloc_counter.hpp"
#include "locate_command.hpp"

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef SWARM_SOURCE_DIR
#error "SWARM_SOURCE_DIR must point at the source tree"
#endif

namespace {

std::vector<std::string> demo_lines() {
  std::ifstream in(std::string(SWARM_SOURCE_DIR) + "/scenarios/locate/fy00-fy01-fy04.jsonl");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

void BM_LocateLines_JsonOnly_Baseline(benchmark::State& state) {
  const auto lines = demo_lines();
  std::size_t n = 0;
  for (auto _ : state) {
    for (const auto& line : lines) benchmark::DoNotOptimize(nlohmann::json::parse(line).dump());
    n += lines.size();
  }
  state.counters["lines/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LocateLines_JsonOnly_Baseline);

void BM_LocateLines(benchmark::State& state) {
  const auto lines = demo_lines();
  swarm::cli::LocateCommand command;
  std::size_t n = 0;
  for (auto _ : state) {
    for (const auto& line : lines) benchmark::DoNotOptimize(command.process_line(line));
    n += lines.size();
  }
  state.counters["lines/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LocateLines);

}  // namespace

BENCHMARK_MAIN();
