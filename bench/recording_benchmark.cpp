// What recording costs per sample, against its floor: RecordingWriter::append (frame, serialise,
// one write(2)) next to a bare write(2) of a buffer of the same size, for a bearing measurement and
// for formation statuses of 10 and 100 drones; and reading a recording back.
#include "alloc_counter.hpp"
#include "swarm/recording/recording_file.hpp"

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace {

using swarm::recording::Record;

std::string bench_file() { return (std::filesystem::temp_directory_path() / ("swarm-recording-bench-" + std::to_string(::getpid()))).string(); }

// A listener's pair-angle measurement (six pairs of four emitters), or a status of `drones` drones.
Record sample(int drones) {
  Record r;
  r.set_receive_ns(123456789);
  if (drones == 0) {
    r.set_topic("swarm/bearing_measurement");
    auto* m = r.mutable_bearing_measurement();
    m->set_receiver(5);
    m->set_round(7);
    for (int k = 0; k < 6; ++k) {
      auto* a = m->add_angles();
      a->set_signal_a(1000u + k);
      a->set_signal_b(2000u + k);
      a->set_rad(0.1 * k + 0.3);
    }
    m->set_sigma_rad(0.0017);
    m->set_stamp_ns(1800000000000000000);
  } else {
    r.set_topic("swarm/formation_status");
    auto* s = r.mutable_formation_status();
    s->set_round(7);
    for (int d = 0; d < drones; ++d) {
      auto* st = s->add_drones();
      st->set_drone(d);
      st->mutable_estimate()->set_x(100.0 + d);
      st->mutable_estimate()->set_y(-3.0 * d);
      st->set_estimated_error_m(0.01 * d);
    }
    s->set_stamp_ns(1800000000000000000);
  }
  return r;
}

void BM_Write_SameBytes_Baseline(benchmark::State& state) {
  const std::string path = bench_file();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const std::string bytes(sample(static_cast<int>(state.range(0))).ByteSizeLong() + 1, 'x');
  for (auto _ : state) benchmark::DoNotOptimize(::write(fd, bytes.data(), bytes.size()));
  ::close(fd);
  std::filesystem::remove(path);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
}
BENCHMARK(BM_Write_SameBytes_Baseline)->Arg(0)->Arg(10)->Arg(100)->ArgName("status_drones");

void BM_RecordingAppend(benchmark::State& state) {
  const std::string path = bench_file();
  swarm::recording::RecordingWriter writer(path, {});
  const Record r = sample(static_cast<int>(state.range(0)));
  const std::size_t before = swarm::bench::allocations();
  for (auto _ : state) writer.append(r);
  state.counters["allocs/sample"] = benchmark::Counter(static_cast<double>(swarm::bench::allocations() - before) / static_cast<double>(state.iterations()));
  state.SetBytesProcessed(static_cast<std::int64_t>(writer.bytes()));
  std::filesystem::remove(path);
}
BENCHMARK(BM_RecordingAppend)->Arg(0)->Arg(10)->Arg(100)->ArgName("status_drones");

void BM_RecordingRead(benchmark::State& state) {
  const std::string path = bench_file();
  {
    swarm::recording::RecordingWriter writer(path, {});
    const Record r = sample(0);
    for (int k = 0; k < 10000; ++k) writer.append(r);
  }
  long records = 0;
  for (auto _ : state) {
    swarm::recording::RecordingReader reader(path);
    Record r;
    while (reader.next(r)) ++records;
  }
  state.counters["records/s"] = benchmark::Counter(static_cast<double>(records), benchmark::Counter::kIsRate);
  std::filesystem::remove(path);
}
BENCHMARK(BM_RecordingRead);

}  // namespace

BENCHMARK_MAIN();
