// What recording costs per sample, against its floor: RecordingFile::write (the recorder's append:
// a Message record into the open chunk, the chunk compressed and written once it holds 1 MiB) for
// each compression, next to a bare write(2) per sample of the same CDR bytes (what the .swarmrec
// recorder did per record), for a bearing measurement and formation statuses of 10 and 100 drones;
// the bytes each sample costs on disk; reading a recording back, and decoding it to JSON.
#include "alloc_counter.hpp"
#include "recording_file.hpp"
#include "sample_json.hpp"
#include "swarm/recording/mcap_reader.hpp"

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

namespace {

using swarm::recording::Compression;
namespace dds = swarm::dds;
namespace msg = swarm::msg;

std::string bench_file() { return (std::filesystem::temp_directory_path() / ("swarm-recording-bench-" + std::to_string(::getpid()) + ".mcap")).string(); }

// A listener's pair-angle measurement (six pairs of four emitters), or a status of `drones` drones,
// as the CDR bytes a Fast DDS writer puts on the wire. `variant` seeds the measured values' noise
// (angles, positions, errors at full double precision, as a mission's are): a recording of one
// sample repeated would flatter every compressor.
std::vector<std::uint8_t> sample(int drones, unsigned variant = 0) {
  std::mt19937_64 rng(variant);
  std::normal_distribution<double> noise(0.0, 1e-3);
  if (drones == 0) {
    msg::BearingMeasurement m;
    m.receiver(5);
    m.round(7 + variant);
    for (std::uint32_t k = 0; k < 6; ++k) {
      msg::SignalPairAngle a;
      a.signal_a(1000u + k);
      a.signal_b(2000u + k);
      a.rad(0.1 * k + 0.3 + noise(rng));
      m.angles().push_back(a);
    }
    m.sigma_rad(0.0017);
    m.stamp_ns(1800000000000000000);
    return dds::encode_cdr(dds::kBearingMeasurement, m);
  }
  msg::FormationStatus s;
  s.round(7 + variant);
  for (int d = 0; d < drones; ++d) {
    msg::DroneStatus st;
    st.drone(d);
    st.estimate().x(100.0 + d + noise(rng));
    st.estimate().y(-3.0 * d + noise(rng));
    st.estimated_error_m(std::abs(noise(rng)));
    s.drones().push_back(st);
  }
  s.stamp_ns(1800000000000000000);
  return dds::encode_cdr(dds::kFormationStatus, s);
}

void BM_Write_SameBytes_Baseline(benchmark::State& state) {
  const std::string path = bench_file();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const auto bytes = sample(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(::write(fd, bytes.data(), bytes.size()));
  ::close(fd);
  std::filesystem::remove(path);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.counters["cdr_bytes"] = static_cast<double>(bytes.size());
}
BENCHMARK(BM_Write_SameBytes_Baseline)->Arg(0)->Arg(10)->Arg(100)->ArgName("status_drones");

void BM_RecordingWrite(benchmark::State& state) {
  const auto compression = static_cast<Compression>(state.range(1));
  const std::string path = bench_file();
  // Distinct samples enough for 4 MiB (four chunks), so that a chunk never holds one twice.
  std::vector<std::vector<std::uint8_t>> samples{sample(static_cast<int>(state.range(0)), 0)};
  const std::size_t variants = std::max<std::size_t>(256, (4u << 20) / samples[0].size());
  for (unsigned v = 1; v < variants; ++v) samples.push_back(sample(static_cast<int>(state.range(0)), v));
  const auto& bytes = samples[0];
  std::uint64_t file_bytes = 0;
  std::size_t allocs = 0;
  {
    swarm::cli::RecordingFile f(path, {7, "recording_benchmark", ""}, swarm::recording::WriterOptions{.compression = compression});
    const std::uint16_t channel = state.range(0) == 0 ? f.channel(dds::kBearingMeasurement) : f.channel(dds::kFormationStatus);
    const std::uint64_t header = f.writer().bytes_written();  // schemas, channels, metadata: once per file
    std::uint64_t t = 1800000000000000000;
    const std::size_t before = swarm::bench::allocations();
    std::size_t k = 0;
    for (auto _ : state) {
      t += 1000;
      f.write(channel, samples[k++ % variants], t, t);
    }
    allocs = swarm::bench::allocations() - before;
    f.writer().close();
    file_bytes = f.writer().bytes_written() - header;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["allocs/sample"] = static_cast<double>(allocs) / n;
  // What a sample costs on disk: chunks, indexes and summary, without the per-file schemas.
  state.counters["disk_bytes/sample"] = static_cast<double>(file_bytes) / n;
  state.counters["cdr_bytes"] = static_cast<double>(bytes.size());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.SetLabel(std::string(compression == Compression::none ? "none" : swarm::recording::compression_name(compression)));
  std::filesystem::remove(path);
}
BENCHMARK(BM_RecordingWrite)
    ->ArgsProduct({{0, 10, 100}, {static_cast<long>(Compression::none), static_cast<long>(Compression::zstd), static_cast<long>(Compression::lz4)}})
    ->ArgNames({"status_drones", "compression"});

void BM_RecordingRead(benchmark::State& state) {
  const std::string path = bench_file();
  {
    swarm::cli::RecordingFile f(path, {7, "recording_benchmark", ""});
    const auto bytes = sample(0);
    std::uint64_t t = 1800000000000000000;
    for (int k = 0; k < 10000; ++k) {
      t += 1000;
      f.write(f.channel(dds::kBearingMeasurement), bytes, t, t);
    }
  }
  long messages = 0;
  for (auto _ : state) {
    const swarm::recording::McapReader reader(path);
    reader.read({}, [&](const swarm::recording::Message& m) { benchmark::DoNotOptimize(m.data.data()); ++messages; });
  }
  state.counters["messages/s"] = benchmark::Counter(static_cast<double>(messages), benchmark::Counter::kIsRate);
  std::filesystem::remove(path);
}
BENCHMARK(BM_RecordingRead);

// `info --samples` and `echo`: a sample to JSON through the run-time IDL reader.
void BM_SampleJson(benchmark::State& state) {
  const auto bytes = sample(static_cast<int>(state.range(0)));
  const std::string type = state.range(0) == 0 ? "swarm::msg::BearingMeasurement" : "swarm::msg::FormationStatus";
  for (auto _ : state) benchmark::DoNotOptimize(swarm::cli::sample_json(type, bytes));
}
BENCHMARK(BM_SampleJson)->Arg(0)->Arg(100)->ArgName("status_drones");

}  // namespace

BENCHMARK_MAIN();
