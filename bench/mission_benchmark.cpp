// Cost of one simulated round (schedule, sensing from truth, estimation, commands, motion) for a
// circle swarm of 10, 100 and 1000 drones, cooperative estimation against the individual baseline.
#include "alloc_counter.hpp"
#include "swarm/control/adjustment.hpp"
#include "swarm/sim/mission.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>

namespace {

using namespace swarm;

struct Swarm {
  control::Formation formation;
  std::map<int, sim::Body> bodies;
};

// FY00 and n-1 drones on a circle with about 20 m between neighbours, deviated by up to 10 %.
Swarm make_swarm(int n) {
  const double radius = (n - 1) * 20.0 / (2.0 * std::numbers::pi);
  Swarm s{control::Formation::circle(std::max(radius, 30.0), n - 1), {}};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const control::Slot& slot : s.formation.slots()) {
    sim::Body b;
    b.id = slot.id;
    const double d = slot.id <= 1 ? 0.0 : 0.07 * s.formation.spacing_m();
    b.position = Eigen::Vector3d(slot.position.x() + d * u(rng), slot.position.y() + d * u(rng), 100.0);
    s.bodies[slot.id] = b;
  }
  return s;
}

// A swarm of n and its controller (σ: the sensor's noise, as the controller knows it).
struct Mission {
  Swarm swarm;
  control::AdjustmentController controller;
  std::mt19937_64 rng{1};
  Mission(int n, control::Estimation estimation, double sigma) : swarm(make_swarm(n)), controller(swarm.formation, config(estimation, sigma)) {}
  static control::AdjustmentConfig config(control::Estimation estimation, double sigma) {
    control::AdjustmentConfig c;
    c.estimation = estimation;
    c.sigma_rad = sigma;
    return c;
  }
};

void round_cost(benchmark::State& state, control::Estimation estimation) {
  const int n = static_cast<int>(state.range(0));
  const sim::BearingSensor sensor({positioning::MeasurementModel::pair_angles, 0.0, Eigen::Vector3d::Zero(), 1});
  std::size_t allocations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Mission mission(n, estimation, 0.0);
    Swarm& s = mission.swarm;
    control::AdjustmentController& controller = mission.controller;
    std::mt19937_64& rng = mission.rng;
    const std::size_t before = bench::allocations();
    state.ResumeTiming();

    const control::RoundMeasurements m = sim::measure_round(1, controller.schedule(1), s.bodies, sensor, rng);
    const control::RoundOutcome out = controller.update(m);
    for (const control::MotionCommand& c : out.commands) {
      sim::Body& b = s.bodies.at(c.drone);
      b.position.head<2>() += c.displacement;
    }
    benchmark::DoNotOptimize(out);
    allocations += bench::allocations() - before;
  }
  state.counters["allocs/round"] = benchmark::Counter(static_cast<double>(allocations), benchmark::Counter::kAvgIterations);
  state.counters["drones"] = n;
}

// A round once the estimator and the policy have a history: the rounds before `timed_round` (6
// unless given) at σ = 0.1° flown untimed, then that round's schedule (the policy against its
// history) or its estimation and commands (the window of three rounds plus the information prior of
// the rest) timed alone.
enum class Part { schedule, estimate };
void round_cost_with_history(benchmark::State& state, Part part, int timed_round = 6) {
  const int n = static_cast<int>(state.range(0));
  const double sigma = 0.1 * std::numbers::pi / 180.0;
  const sim::BearingSensor sensor({positioning::MeasurementModel::pair_angles, sigma, Eigen::Vector3d::Zero(), 1});
  std::size_t allocations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Mission mission(n, control::Estimation::cooperative, sigma);
    Swarm& s = mission.swarm;
    control::AdjustmentController& controller = mission.controller;
    std::mt19937_64& rng = mission.rng;
    for (int round = 1; round < timed_round; ++round) {
      const control::RoundMeasurements m = sim::measure_round(round, controller.schedule(round), s.bodies, sensor, rng);
      for (const control::MotionCommand& c : controller.update(m).commands) s.bodies.at(c.drone).position.head<2>() += c.displacement;
    }
    std::size_t before = bench::allocations();
    if (part == Part::schedule) state.ResumeTiming();
    const std::vector<int> emitters = controller.schedule(timed_round);
    if (part == Part::schedule) {
      state.PauseTiming();
      allocations += bench::allocations() - before;
    }
    if (part == Part::estimate) {
      const control::RoundMeasurements m = sim::measure_round(timed_round, emitters, s.bodies, sensor, rng);
      before = bench::allocations();
      state.ResumeTiming();
      benchmark::DoNotOptimize(controller.update(m));
      allocations += bench::allocations() - before;
    } else {
      state.ResumeTiming();  // balanced with the PauseTiming at the top of the next iteration
    }
  }
  state.counters["allocs/round"] = benchmark::Counter(static_cast<double>(allocations), benchmark::Counter::kAvgIterations);
  state.counters["drones"] = n;
}

void BM_Round_Individual_Baseline(benchmark::State& s) { round_cost(s, control::Estimation::individual); }
void BM_Round_Cooperative(benchmark::State& s) { round_cost(s, control::Estimation::cooperative); }
BENCHMARK(BM_Round_Individual_Baseline)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Round_Cooperative)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
void BM_Estimate_WithHistory(benchmark::State& s) { round_cost_with_history(s, Part::estimate); }
void BM_Schedule_WithHistory(benchmark::State& s) { round_cost_with_history(s, Part::schedule); }
BENCHMARK(BM_Estimate_WithHistory)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(5);
// Wall time: the policy scores on one thread per core (the CPU column would count the main one only).
BENCHMARK(BM_Schedule_WithHistory)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();
// The same estimate at round 40: the history couples every drone with every drone that emitted in
// the rounds it kept, so a round costs more the longer the mission has run
// (docs/results/2026-12-22-solver-benchmarks.md).
void BM_Estimate_LateInTheMission(benchmark::State& s) { round_cost_with_history(s, Part::estimate, 40); }
BENCHMARK(BM_Estimate_LateInTheMission)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
