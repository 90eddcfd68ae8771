// libpositioning solve costs on the contest geometry, each next to a baseline in the same run:
//   closed form: the seed's inscribed-circle construction (baseline) vs the linear inversion form
//   ML:          Gauss-Newton with a central-difference Jacobian (baseline) vs analytic Levenberg-Marquardt
//   locate():    the whole front door (validation, candidates, refinement, gate, prior)
//   anonymous:   assignment enumeration with one and two extra emitters
#include "alloc_counter.hpp"
#include "request_builder.hpp"
#include "swarm/positioning/closed_form.hpp"
#include "swarm/positioning/ml.hpp"

#include <Eigen/Cholesky>
#include <fmt/format.h>
#include <benchmark/benchmark.h>

#include <random>

namespace {

using namespace swarm::positioning;
using swarm::testing::deg;
using swarm::testing::nominal_slot;
using swarm::testing::RequestBuilder;
using swarm::testing::table1_position;

// FY02 at its Table 1 position, pair angles to the given slots, plus σ = 0.1° noise.
Problem noisy_problem(std::initializer_list<int> slots, std::uint64_t seed = 7) {
  std::vector<Vec2> emitters;
  for (int k : slots) emitters.push_back(nominal_slot(k));
  Problem p = make_problem(MeasurementModel::pair_angles, emitters, table1_position(2));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, deg(0.1));
  for (IndexedAngle& a : p.angles) a.rad += noise(rng);
  return p;
}

void report_allocations(benchmark::State& state, std::size_t before) {
  state.counters["allocs/op"] =
      benchmark::Counter(static_cast<double>(swarm::bench::allocations() - before), benchmark::Counter::kAvgIterations);
}

void closed_form(benchmark::State& state, ClosedFormKind kind) {
  const Problem p = noisy_problem({0, 1, 4});
  Triple t;
  choose_triple(p, t);
  const std::size_t before = swarm::bench::allocations();
  for (auto _ : state) benchmark::DoNotOptimize(closed_form_candidates(p, t, kind));
  report_allocations(state, before);
}
void BM_ClosedForm_SeedInscribedCircles_Baseline(benchmark::State& s) { closed_form(s, ClosedFormKind::inscribed_circles); }
void BM_ClosedForm_Inversion(benchmark::State& s) { closed_form(s, ClosedFormKind::inversion); }
BENCHMARK(BM_ClosedForm_SeedInscribedCircles_Baseline);
BENCHMARK(BM_ClosedForm_Inversion);

// Baseline ML: plain Gauss-Newton with a numerical Jacobian, the way a first implementation is
// often written. Same stopping rule as refine().
Vec2 gauss_newton_numeric(const Problem& p, Vec2 x) {
  const int m = p.measurement_count();
  Eigen::MatrixXd jac(m, 2);
  Eigen::VectorXd r(m);
  for (int it = 0; it < 50; ++it) {
    for (int i = 0; i < m; ++i) {
      r(i) = residual(p, i, x, 0.0);
      for (int k = 0; k < 2; ++k) {
        Vec2 h = Vec2::Zero();
        h(k) = 1e-6;
        jac(i, k) = -(residual(p, i, x + h, 0.0) - residual(p, i, x - h, 0.0)) / 2e-6;
      }
    }
    const Vec2 step = (jac.transpose() * jac).ldlt().solve(jac.transpose() * r);
    x += step;
    // A numerical Jacobian cannot resolve steps much below its own difference error.
    if (step.norm() <= 1e-9 * x.norm()) break;
  }
  return x;
}

void ml(benchmark::State& state, std::initializer_list<int> slots, bool baseline) {
  const Problem p = noisy_problem(slots);
  Triple t;
  choose_triple(p, t);
  const Candidates c = closed_form_candidates(p, t, ClosedFormKind::inversion);
  Vec2 start = c.position[0];
  for (int i = 1; i < c.count; ++i)
    if ((c.position[i] - table1_position(2)).norm() < (start - table1_position(2)).norm()) start = c.position[i];
  const std::size_t before = swarm::bench::allocations();
  for (auto _ : state) {
    if (baseline) benchmark::DoNotOptimize(gauss_newton_numeric(p, start));
    else benchmark::DoNotOptimize(refine(p, start));
  }
  report_allocations(state, before);
}
void BM_ML_3Emitters_NumericGaussNewton_Baseline(benchmark::State& s) { ml(s, {0, 1, 4}, true); }
void BM_ML_3Emitters(benchmark::State& s) { ml(s, {0, 1, 4}, false); }
void BM_ML_4Emitters_NumericGaussNewton_Baseline(benchmark::State& s) { ml(s, {0, 1, 4, 7}, true); }
void BM_ML_4Emitters(benchmark::State& s) { ml(s, {0, 1, 4, 7}, false); }
BENCHMARK(BM_ML_3Emitters_NumericGaussNewton_Baseline);
BENCHMARK(BM_ML_3Emitters);
BENCHMARK(BM_ML_4Emitters_NumericGaussNewton_Baseline);
BENCHMARK(BM_ML_4Emitters);

void locate_bench(benchmark::State& state, const LocateRequest& r) {
  const std::size_t before = swarm::bench::allocations();
  for (auto _ : state) {
    auto fix = locate(r);
    if (!fix) state.SkipWithError(fix.error().message.c_str());
    benchmark::DoNotOptimize(fix);
  }
  report_allocations(state, before);
}

LocateRequest fy02_request(std::initializer_list<int> slots, bool bearings) {
  RequestBuilder b(table1_position(2), 0.3);
  for (int k : slots) b.known(k, nominal_slot(k));
  b.prior(nominal_slot(2)).sigma(deg(0.1));
  return bearings ? b.bearings() : b.angles();
}

void BM_Locate_3Emitters_Angles(benchmark::State& s) { locate_bench(s, fy02_request({0, 1, 4}, false)); }
void BM_Locate_4Emitters_Angles(benchmark::State& s) { locate_bench(s, fy02_request({0, 1, 4, 7}, false)); }
void BM_Locate_4Emitters_Bearings(benchmark::State& s) { locate_bench(s, fy02_request({0, 1, 4, 7}, true)); }
BENCHMARK(BM_Locate_3Emitters_Angles);
BENCHMARK(BM_Locate_4Emitters_Angles);
BENCHMARK(BM_Locate_4Emitters_Bearings);

LocateRequest anonymous_request(std::initializer_list<int> hidden) {
  RequestBuilder b(table1_position(2), 0.3);
  b.known_slots({0, 1}).candidate_slots({3, 4, 5, 6, 7, 8, 9}).prior(nominal_slot(2)).sigma(deg(0.1));
  int n = 0;
  for (int k : hidden) b.anonymous(fmt::format("s{}", ++n), nominal_slot(k));
  return b.angles();
}
void BM_Anonymous_1Extra(benchmark::State& s) { locate_bench(s, anonymous_request({4})); }
void BM_Anonymous_2Extra(benchmark::State& s) { locate_bench(s, anonymous_request({4, 7})); }
BENCHMARK(BM_Anonymous_1Extra);
BENCHMARK(BM_Anonymous_2Extra);

}  // namespace

BENCHMARK_MAIN();
