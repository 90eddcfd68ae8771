// DDS round latency, measured in one run next to its baseline:
//   * baseline: one-way latency of a bare Fast DDS ping-pong between two processes (same QoS kind:
//     RELIABLE, KEEP_LAST, same participant setup and loopback profile),
//   * the mission: schedule published → all estimates received, as swarm-formation measures it each
//     round, p50/p99 for 10 drones (one process each) and 100 drones (10 processes of 10),
//   * CPU time and peak RSS per drone agent,
//   * the same missions with `swarmctl record` subscribed to every topic (the recording overhead:
//     one more reliable reader per topic taking every sample's CDR into an MCAP chunk, and the samples
//     it counts dropped), next to the runs without; --recording runs only these, at 10, 100 and 1000 drones.
//   * the floor: Cyclone DDS's `ddsperf` ping-pong round trip on the same machine (when installed),
//     and a bare UDP ping-pong on 127.0.0.1 under both (no middleware),
//   * the round's DDS floor: the 10- and 100-drone rounds as the same processes, topics, QoS and
//     samples carry them with nothing computed (round_floor.hpp; --floor-only runs just the hops and these),
//   * 1000 drones, 10 processes of 100: rounds per second and the mission's total peak RSS,
//   * --secure: the 10- and 100-drone missions again with DDS Security (deploy/security/make-pki.sh:
//     authenticated, access-controlled, encrypted), and each mission's start to its first schedule
//     (discovery, and the handshakes when secure),
//   * --flight: the flying missions instead (bench/scenarios/flight-*.textproto, real time, 10 Hz):
//     the control loop's latency, the round's last estimate in → the step's velocity commands out,
//     and a whole step, every drone's IMU state in → commands out, with 7 and 100 drones.
// Usage: dds_round_latency [--pings N] [--quick] [--secure] [--flight] [--floor-only] [--recording] [--profile FILE]   (prints a table and one JSON line)
#include "child_process.hpp"
#include "process_stats.hpp"
#include "round_floor.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/shutdown.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>
#include <tuple>

namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using swarm::cli::ChildProcess;

constexpr swarm::dds::Topic<swarm::msg::MotionCommand, swarm::msg::MotionCommandPubSubType> kPing{"bench/ping", 1, false, false};
constexpr swarm::dds::Topic<swarm::msg::MotionCommand, swarm::msg::MotionCommandPubSubType> kPong{"bench/pong", 1, false, false};

const std::string kBin = std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
const std::string kSource = SWARM_SOURCE_DIR;

using swarm::bench::mean;
using swarm::bench::percentile;
using swarm::bench::ProcessUsage;
using swarm::bench::usage;

int pong(int domain) {
  swarm::dds::block_shutdown_signals();
  swarm::dds::EventLoop loop;
  swarm::dds::SignalWatcher watcher([&](int) { loop.stop(); });
  swarm::dds::ParticipantOptions po;
  po.domain = domain;
  po.name = "bench pong";
  swarm::dds::Participant p(po);
  auto out = p.writer(kPong);
  p.reader(kPing, [&](const swarm::msg::MotionCommand& m, const auto&) { out.write(m); });
  const pid_t parent = ::getppid();  // stops with the benchmark, even one killed
  while (loop.run_until(Clock::now() + 100ms) && ::getppid() == parent) {
  }
  return 0;
}

// One-way latencies (RTT / 2) in microseconds. `from_listener`: the next ping is written from the
// reader's listener as the pong arrives (no hand-off to another thread, as ddsperf's ping does);
// else the main thread waits for each pong on a condition variable (one thread wake-up more per
// round trip, as a service's event loop has).
std::vector<double> ping(int domain, int count, const std::map<std::string, std::string>& env, const std::string& log, bool from_listener) {
  ChildProcess child({kBin + "/dds_round_latency", "--pong", std::to_string(domain)}, env, log);
  swarm::dds::ParticipantOptions po;
  po.domain = domain;
  po.name = "bench ping";
  swarm::dds::Participant p(po);
  auto out = p.writer(kPing);
  std::mutex m;
  std::condition_variable cv;
  std::uint32_t got = 0;
  const int total = count + 50;  // 50 warm-up rounds
  std::vector<double> us;
  Clock::time_point t0;
  auto send = [&](int k) {
    swarm::msg::MotionCommand c;
    c.round(static_cast<std::uint32_t>(k));
    t0 = Clock::now();
    out.write(c);
  };
  p.reader(kPong, [&](const swarm::msg::MotionCommand& c, const auto&) {
    std::lock_guard lock(m);
    got = c.round();
    if (from_listener && static_cast<int>(got) <= total) {
      if (static_cast<int>(got) > 50) us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / 2.0);
      if (static_cast<int>(got) < total) send(static_cast<int>(got) + 1);
    }
    cv.notify_one();
  });
  const auto until = Clock::now() + 15s;
  while (out.matched() < 1 && Clock::now() < until) std::this_thread::sleep_for(10ms);
  std::this_thread::sleep_for(500ms);  // the pong's writer matches our reader too
  if (from_listener) {
    std::unique_lock lock(m);
    send(1);
    cv.wait_for(lock, 60s, [&] { return static_cast<int>(got) >= total; });
  } else {
    for (int k = 1; k <= total; ++k) {
      std::unique_lock lock(m);
      send(k);
      if (!cv.wait_for(lock, 1s, [&] { return got == static_cast<std::uint32_t>(k); })) continue;
      if (k > 50) us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / 2.0);
    }
  }
  child.stop();
  return us;
}

// The operating system's floor under both: a bare UDP ping-pong on 127.0.0.1 between two processes
// (blocking recvfrom, no middleware). Round trips in microseconds.
std::vector<double> udp_rtt(int count) {
  auto bound_socket = [] {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return std::pair{-1, a};
    socklen_t len = sizeof a;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    timeval tv{1, 0};  // a lost datagram ends the run instead of hanging it
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    return std::pair{fd, a};
  };
  const auto [ping_fd, ping_addr] = bound_socket();
  const auto [pong_fd, pong_addr] = bound_socket();
  std::vector<double> us;
  if (ping_fd < 0 || pong_fd < 0) {
    if (ping_fd >= 0) ::close(ping_fd);
    if (pong_fd >= 0) ::close(pong_fd);
    return us;
  }
  const int total = count + 50;  // 50 warm-up round trips
  const pid_t child = ::fork();
  if (child == 0) {
    char b[64];
    for (int k = 0; k < total; ++k) {
      const ssize_t n = ::recv(pong_fd, b, sizeof b, 0);
      if (n <= 0) break;
      ::sendto(pong_fd, b, static_cast<std::size_t>(n), 0, reinterpret_cast<const sockaddr*>(&ping_addr), sizeof ping_addr);
    }
    ::_exit(0);
  }
  char b[64] = {};
  for (int k = 0; k < total && child > 0; ++k) {
    const auto t0 = Clock::now();
    ::sendto(ping_fd, b, 48, 0, reinterpret_cast<const sockaddr*>(&pong_addr), sizeof pong_addr);
    if (::recv(ping_fd, b, sizeof b, 0) <= 0) break;
    if (k >= 50) us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  if (child > 0) ::waitpid(child, nullptr, 0);
  ::close(ping_fd);
  ::close(pong_fd);
  return us;
}

// Cyclone DDS's own ping-pong (`ddsperf`, Debian cyclonedds-tools) on the same machine, loopback-only
// (deploy/cyclonedds/loopback.xml): the floor the project's hop is compared with, measured in the
// same run. Round trips in microseconds, from ddsperf's per-second lines; none when it is missing.
struct DdsperfRtt {
  bool ran = false;
  double p50_us = 0, p99_us = 0;
  long roundtrips = 0;
};

std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ::access((d + "/" + name).c_str(), X_OK) == 0) return d + "/" + name;
  return {};
}

DdsperfRtt ddsperf_rtt(int domain, int seconds, const std::string& dir) {
  DdsperfRtt r;
  const std::string exe = find_in_path("ddsperf");
  if (exe.empty()) return r;
  const std::map<std::string, std::string> env{{"CYCLONEDDS_URI", "file://" + kSource + "/deploy/cyclonedds/loopback.xml"}};
  // Bounded too: a benchmark killed meanwhile would otherwise leave the pong running (its own group).
  ChildProcess pong({exe, "-D", std::to_string(seconds + 15), "-i", std::to_string(domain), "pong"}, env, dir + "/ddsperf-pong.log",
                    dir + "/ddsperf-pong.out");
  const std::string out = dir + "/ddsperf-ping.out";
  {
    ChildProcess ping({exe, "-D", std::to_string(seconds), "-i", std::to_string(domain), "ping", "100Hz"}, env, dir + "/ddsperf-ping.log", out);
    const auto until = Clock::now() + std::chrono::seconds(seconds + 10);
    while (!ping.poll() && Clock::now() < until) std::this_thread::sleep_for(50ms);
  }
  pong.stop();
  // "... mean 52.3us min 35.1us 50% 50.2us 90% 61.0us 99% 90.4us max 120.3us cnt 100": one line per
  // second; the run's p50 is the median of the seconds' medians, its p99 the median of their p99s.
  std::ifstream in(out);
  const std::regex re(R"(50% ([0-9.]+)us 90% [0-9.]+us 99% ([0-9.]+)us max [0-9.]+us cnt (\d+))");
  std::vector<double> p50, p99;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, re)) continue;
    p50.push_back(std::stod(m[1]));
    p99.push_back(std::stod(m[2]));
    r.roundtrips += std::stol(m[3]);
  }
  r.ran = !p50.empty();
  r.p50_us = percentile(p50, 0.5);
  r.p99_us = percentile(p99, 0.5);
  return r;
}

struct MissionNumbers {
  int drones = 0, per_process = 0, rounds = 0;
  bool recorded = false, secure = false;
  double start_ms = 0;       // the formation's start → its first schedule (discovery, muster, handshakes)
  long recorded_bytes = 0;
  long recorded_samples = 0, recorder_dropped = -1;  // as the recorder reports them (-1: no report)
  std::string recorder = "-";                         // "-" none, "mcap" this build's, "baseline" --baseline-recorder's
  double recorder_cpu_s = 0;
  double p50_ms = 0, p99_ms = 0, mean_ms = 0;
  // The emitter policy's part of each round (before its schedule is written), and the rest: the
  // schedule written → the last estimate in, the round as the floor measures it.
  double plan_p50_ms = 0, from_schedule_p50_ms = 0, from_schedule_p99_ms = 0;
  double cpu_ms_per_drone_round = 0, rss_mb_per_drone = 0, rss_mb_per_process = 0;
  double rounds_per_s = 0;   // rounds over the time from the first round's end to the last's
  double rss_mb_total = 0;   // every process of the mission: drones, positioning, formation
  long udp_drops = -1;       // datagrams the kernel dropped for a full receive buffer meanwhile (-1: unknown)
};

// The kernel's count of UDP datagrams dropped because a socket's receive buffer was full
// (/proc/net/snmp, Udp RcvbufErrors): host-wide, so read around a mission that runs alone.
std::optional<long> udp_receive_buffer_errors() {
  std::ifstream in("/proc/net/snmp");
  std::string names, values;
  while (std::getline(in, names) && std::getline(in, values)) {
    if (names.rfind("Udp:", 0) != 0) continue;
    std::istringstream n(names), v(values);
    std::string name, value;
    while (n >> name && v >> value)
      if (name == "RcvbufErrors") return std::stol(value);
  }
  return std::nullopt;
}

// The time of a logfmt line (ts=2026-12-18T07:20:18.158758Z), in seconds of the day.
std::optional<double> log_time_s(const std::string& line) {
  static const std::regex re(R"(ts=\d{4}-\d{2}-\d{2}T(\d{2}):(\d{2}):(\d{2}\.\d+)Z)");
  std::smatch m;
  if (!std::regex_search(line, m, re)) return std::nullopt;
  return std::stod(m[1]) * 3600.0 + std::stod(m[2]) * 60.0 + std::stod(m[3]);
}

// `recorder`: the swarmctl whose `record` runs alongside (default: this build's; --baseline-recorder
// names another build's, to compare recorders in one run).
MissionNumbers mission(const std::string& scenario, int drones, int per_process, int domain, const std::map<std::string, std::string>& env,
                       const std::string& dir, bool record, const std::string& recorder_bin = "") {
  MissionNumbers n;
  n.drones = drones;
  n.per_process = per_process;
  n.recorded = record;
  const std::optional<long> drops_before = udp_receive_buffer_errors();
  const std::string sc = kSource + "/bench/scenarios/" + scenario;
  std::vector<std::unique_ptr<ChildProcess>> ps;
  const std::string recording = dir + (recorder_bin.empty() ? "/bench.mcap" : "/bench-baseline.rec");
  n.recorder = !record ? "-" : recorder_bin.empty() ? "mcap" : "baseline";
  std::unique_ptr<ChildProcess> recorder;
  if (record) {
    recorder = std::make_unique<ChildProcess>(std::vector<std::string>{recorder_bin.empty() ? kBin + "/swarmctl" : recorder_bin, "record", "--domain", std::to_string(domain), "-o", recording},
                                              env, dir + "/record.log", dir + "/record.stdout");
    std::this_thread::sleep_for(500ms);  // subscribed before the services start, as `swarmctl run --record` is
  }
  auto common = [&](std::vector<std::string> a) {
    a.insert(a.end(), {"--scenario", sc, "--domain", std::to_string(domain)});
    return a;
  };
  ps.push_back(std::make_unique<ChildProcess>(common({kBin + "/swarm-positioning"}), env, dir + "/positioning.log"));
  auto formation = std::make_unique<ChildProcess>(common({kBin + "/swarm-formation", "--start-timeout-ms", "60000"}), env, dir + "/formation.log");
  std::vector<ChildProcess*> agents;
  for (int k = 0; k < drones; k += per_process) {
    ps.push_back(std::make_unique<ChildProcess>(common({kBin + "/swarm-drone-sim", "--ids", fmt::format("{}-{}", k, std::min(drones, k + per_process) - 1)}),
                                                env, fmt::format("{}/drone-{}.log", dir, k)));
    agents.push_back(ps.back().get());
  }
  // Until the formation's last round (its exit), then the drones' usage while they still run. The
  // formation's peak RSS is read while it runs (it is reaped when it exits).
  const auto until = Clock::now() + 600s;
  double formation_hwm = 0;
  while (!formation->poll() && Clock::now() < until) {
    formation_hwm = std::max(formation_hwm, usage(formation->pid()).hwm_mb);
    std::this_thread::sleep_for(50ms);
  }
  double cpu = 0, hwm = 0;
  for (ChildProcess* a : agents) {
    const ProcessUsage u = usage(a->pid());
    cpu += u.cpu_s;
    hwm += u.hwm_mb;
  }
  n.rss_mb_total = hwm + usage(ps.front()->pid()).hwm_mb + formation_hwm;
  if (const auto after = udp_receive_buffer_errors(); after && drops_before) n.udp_drops = *after - *drops_before;
  formation->stop();
  for (auto it = ps.rbegin(); it != ps.rend(); ++it) (*it)->stop();
  if (recorder) {
    n.recorder_cpu_s = usage(recorder->pid()).cpu_s;
    recorder->stop();
    n.recorded_bytes = static_cast<long>(std::filesystem::file_size(recording));
    // "recorded N samples to FILE (D dropped): ...": what it took, and what its writers sent that it never got.
    std::ifstream rlog(dir + "/record.stdout");
    // (A baseline recorder may not count drops: "recorded N samples to FILE: ...".)
    const std::regex counted("recorded ([0-9]+) samples to [^ :]+( \\(([0-9]+) dropped)?");
    for (std::string line; std::getline(rlog, line);)
      if (std::smatch m; std::regex_search(line, m, counted)) {
        n.recorded_samples = std::stol(m[1]);
        if (m[3].matched) n.recorder_dropped = std::stol(m[3]);
      }
  }
  n.secure = env.count("SWARM_SECURITY_DIR") > 0;
  std::ifstream log(dir + "/formation.log");
  std::vector<double> ms, ends, plan, from_schedule;
  std::optional<double> started;
  const std::regex re(" latency_ms=([0-9.]+) plan_ms=([0-9.]+)");
  for (std::string line; std::getline(log, line);) {
    std::smatch m;
    if (!started && line.find("event=start ") != std::string::npos) started = log_time_s(line);
    if (!std::regex_search(line, m, re)) continue;
    ms.push_back(std::stod(m[1]));
    plan.push_back(std::stod(m[2]));
    from_schedule.push_back(ms.back() - plan.back());
    if (const auto t = log_time_s(line)) {
      // The first round's line comes when it ends: its schedule went out its latency earlier.
      if (ends.empty() && started) n.start_ms = 1000.0 * (*t - *started) - ms.back();
      ends.push_back(*t);
    }
  }
  if (ends.size() >= 2 && ends.back() > ends.front()) n.rounds_per_s = static_cast<double>(ends.size() - 1) / (ends.back() - ends.front());
  n.rounds = static_cast<int>(ms.size());
  n.p50_ms = percentile(ms, 0.5);
  n.p99_ms = percentile(ms, 0.99);
  n.mean_ms = mean(ms);
  n.plan_p50_ms = percentile(plan, 0.5);
  n.from_schedule_p50_ms = percentile(from_schedule, 0.5);
  n.from_schedule_p99_ms = percentile(from_schedule, 0.99);
  n.cpu_ms_per_drone_round = n.rounds ? 1000.0 * cpu / drones / n.rounds : 0.0;
  n.rss_mb_per_process = hwm / static_cast<double>(agents.size());
  n.rss_mb_per_drone = hwm / drones;
  return n;
}

struct FlightNumbers {
  int drones = 0, per_process = 1, rounds = 0;
  double control_p50_ms = 0, control_p99_ms = 0, step_p50_ms = 0, step_p99_ms = 0, round_p50_ms = 0, round_p99_ms = 0;
  double cpu_ms_per_drone_step = 0;
  int late_steps = 0;
};

// A flying mission in real time: what swarm-formation logs of its control loop.
FlightNumbers flight(const std::string& scenario, int drones, int per_process, int domain, const std::map<std::string, std::string>& env,
                     const std::string& dir) {
  FlightNumbers n;
  n.drones = drones;
  n.per_process = per_process;
  const std::string sc = kSource + "/bench/scenarios/" + scenario;
  auto common = [&](std::vector<std::string> a) {
    a.insert(a.end(), {"--scenario", sc, "--domain", std::to_string(domain)});
    return a;
  };
  std::vector<std::unique_ptr<ChildProcess>> ps;
  ps.push_back(std::make_unique<ChildProcess>(common({kBin + "/swarm-positioning"}), env, dir + "/positioning.log"));
  auto formation = std::make_unique<ChildProcess>(common({kBin + "/swarm-formation", "--start-timeout-ms", "60000", "--time-scale", "1"}), env,
                                                  dir + "/flight-formation.log");
  std::vector<ChildProcess*> agents;
  for (int k = 0; k < drones; k += per_process) {
    ps.push_back(std::make_unique<ChildProcess>(common({kBin + "/swarm-drone-sim", "--ids", fmt::format("{}-{}", k, std::min(drones, k + per_process) - 1)}),
                                                env, fmt::format("{}/drone-{}.log", dir, k)));
    agents.push_back(ps.back().get());
  }
  const auto until = Clock::now() + 600s;
  while (!formation->poll() && Clock::now() < until) std::this_thread::sleep_for(50ms);
  double cpu = 0;
  for (ChildProcess* a : agents) cpu += usage(a->pid()).cpu_s;
  formation->stop();
  for (auto it = ps.rbegin(); it != ps.rend(); ++it) (*it)->stop();
  std::ifstream log(dir + "/flight-formation.log");
  std::vector<double> control, round;
  const std::regex per_round(R"(event=round .* latency_ms=([0-9.]+) control_ms=([0-9.]+))");
  const std::regex done(R"(steps=(\d+) .*late_steps=(\d+) .*step_ms_p50=([0-9.]+) step_ms_p99=([0-9.]+))");
  int steps = 0;
  for (std::string line; std::getline(log, line);) {
    std::smatch m;
    if (std::regex_search(line, m, per_round)) {
      round.push_back(std::stod(m[1]));
      control.push_back(std::stod(m[2]));
    } else if (std::regex_search(line, m, done)) {
      steps = std::stoi(m[1]);
      n.late_steps = std::stoi(m[2]);
      n.step_p50_ms = std::stod(m[3]);
      n.step_p99_ms = std::stod(m[4]);
    }
  }
  n.rounds = static_cast<int>(control.size());
  n.control_p50_ms = percentile(control, 0.5);
  n.control_p99_ms = percentile(control, 0.99);
  n.round_p50_ms = percentile(round, 0.5);
  n.round_p99_ms = percentile(round, 0.99);
  n.cpu_ms_per_drone_step = steps ? 1000.0 * cpu / drones / steps : 0.0;
  return n;
}

int run_flights(const std::vector<double>& one_way, int domain, const std::map<std::string, std::string>& env, const std::string& dir) {
  std::vector<FlightNumbers> runs;
  for (const auto& [scenario, drones, per] : {std::tuple{"flight-7.textproto", 7, 1}, std::tuple{"flight-100.textproto", 100, 10}})
    runs.push_back(flight(scenario, drones, per, domain, env, dir));
  std::cout << fmt::format("bare Fast DDS ping-pong: one-way p50 {:.1f} us, p99 {:.1f} us ({} samples)\n", percentile(one_way, 0.5),
                           percentile(one_way, 0.99), one_way.size());
  std::cout << fmt::format("{:>7} {:>10} {:>7} {:>22} {:>22} {:>22} {:>16} {:>11}\n", "drones", "drones/pr", "rounds", "control p50/p99 (ms)",
                           "step p50/p99 (ms)", "round p50/p99 (ms)", "CPU/drone/step", "late steps");
  nlohmann::ordered_json j;
  j["ping_one_way_us"] = {{"p50", percentile(one_way, 0.5)}, {"p99", percentile(one_way, 0.99)}};
  for (const FlightNumbers& n : runs) {
    std::cout << fmt::format("{:>7} {:>10} {:>7} {:>10.3f} / {:>9.3f} {:>10.3f} / {:>9.3f} {:>10.2f} / {:>9.2f} {:>13.3f} ms {:>11}\n", n.drones,
                             n.per_process, n.rounds, n.control_p50_ms, n.control_p99_ms, n.step_p50_ms, n.step_p99_ms, n.round_p50_ms, n.round_p99_ms,
                             n.cpu_ms_per_drone_step, n.late_steps);
    j[fmt::format("flight_{}", n.drones)] = {{"rounds", n.rounds}, {"control_p50_ms", n.control_p50_ms}, {"control_p99_ms", n.control_p99_ms},
                                             {"step_p50_ms", n.step_p50_ms}, {"step_p99_ms", n.step_p99_ms}, {"round_p50_ms", n.round_p50_ms},
                                             {"round_p99_ms", n.round_p99_ms}, {"cpu_ms_per_drone_step", n.cpu_ms_per_drone_step},
                                             {"late_steps", n.late_steps}};
  }
  std::cout << j.dump() << "\n";
  return 0;
}

// --recording: per mission, the rounds without and with the recorder (and the baseline's), what it took and dropped,
// its CPU, and the bytes a sample cost in the file.
void print_recording(const std::vector<MissionNumbers>& runs) {
  std::cout << fmt::format("{:>7} {:>9} {:>7} {:>9} {:>9} {:>9} {:>10} {:>8} {:>12} {:>11} {:>13} {:>12}\n", "drones", "recorder", "rounds", "p50 (ms)",
                           "p99 (ms)", "rounds/s", "samples", "dropped", "file (kB)", "bytes/smp", "CPU (s)", "CPU/smp (us)");
  for (const MissionNumbers& n : runs)
    std::cout << fmt::format("{:>7} {:>9} {:>7} {:>9.2f} {:>9.2f} {:>9.2f} {:>10} {:>8} {:>12.1f} {:>11.1f} {:>13.2f} {:>12.1f}\n", n.drones,
                             n.recorder, n.rounds, n.p50_ms, n.p99_ms, n.rounds_per_s, n.recorded ? std::to_string(n.recorded_samples) : "-",
                             n.recorded ? std::to_string(n.recorder_dropped) : "-", static_cast<double>(n.recorded_bytes) / 1024.0,
                             n.recorded_samples ? static_cast<double>(n.recorded_bytes) / static_cast<double>(n.recorded_samples) : 0.0, n.recorder_cpu_s,
                             n.recorded_samples ? n.recorder_cpu_s * 1e6 / static_cast<double>(n.recorded_samples) : 0.0);
  nlohmann::json j = nlohmann::json::array();
  for (const MissionNumbers& n : runs)
    j.push_back({{"drones", n.drones}, {"recorder", n.recorder}, {"rounds", n.rounds}, {"p50_ms", n.p50_ms}, {"p99_ms", n.p99_ms}, {"rounds_per_s", n.rounds_per_s},
                 {"recorded_samples", n.recorded_samples}, {"recorder_dropped", n.recorder_dropped}, {"recording_bytes", n.recorded_bytes},
                 {"recorder_cpu_s", n.recorder_cpu_s}});
  std::cout << j.dump() << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--pong") return pong(std::stoi(argv[2]));
  if (argc > 2 && std::string(argv[1]) == "--floor-role") return swarm::bench::floor_role(argc, argv);
  int pings = 2000;
  bool quick = false, flying = false, secure = false, floor_only = false, recording_only = false;
  std::string baseline_recorder;
  std::string profile = kSource + "/deploy/fastdds/loopback.xml";
  for (int k = 1; k < argc; ++k) {
    if (std::string(argv[k]) == "--pings" && k + 1 < argc) pings = std::stoi(argv[++k]);
    // Another loopback-only profile, e.g. deploy/fastdds/loopback-shm.xml (shared memory).
    if (std::string(argv[k]) == "--profile" && k + 1 < argc) profile = std::filesystem::absolute(argv[++k]).string();
    if (std::string(argv[k]) == "--quick") quick = true;
    if (std::string(argv[k]) == "--flight") flying = true;
    if (std::string(argv[k]) == "--secure") secure = true;
    if (std::string(argv[k]) == "--floor-only") floor_only = true;
    if (std::string(argv[k]) == "--recording") recording_only = true;
    // With --recording: another build's swarmctl, whose `record` runs each mission too.
    if (std::string(argv[k]) == "--baseline-recorder" && k + 1 < argc) baseline_recorder = std::filesystem::absolute(argv[++k]).string();
  }
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", profile.c_str(), 1);
  const int domain = 10 + static_cast<int>(::getpid() % 200);
  const std::map<std::string, std::string> env{{"FASTRTPS_DEFAULT_PROFILES_FILE", profile}, {"SWARM_DOMAIN_ID", std::to_string(domain)}};
  const std::string dir = (std::filesystem::temp_directory_path() / fmt::format("swarm-bench-{}", ::getpid())).string();
  std::filesystem::create_directories(dir);

  if (recording_only) {
    // The recorder's cost and completeness alone: each mission without and with `swarmctl record`.
    std::vector<MissionNumbers> runs;
    for (const auto& [scenario, drones, per] : {std::tuple{"latency-10.textproto", 10, 1}, std::tuple{"latency-100.textproto", 100, 10},
                                                std::tuple{quick ? "latency-1000-quick.textproto" : "latency-1000.textproto", 1000, 100}})
    {
      for (bool record : {false, true}) runs.push_back(mission(scenario, drones, per, domain, env, dir, record));
      if (!baseline_recorder.empty()) runs.push_back(mission(scenario, drones, per, domain, env, dir, true, baseline_recorder));
    }
    print_recording(runs);
    std::filesystem::remove_all(dir);
    return 0;
  }
  const std::vector<double> one_way = ping(domain, quick ? 200 : pings, env, dir + "/pong.log", false);
  const std::vector<double> one_way_listener = ping(domain, quick ? 200 : pings, env, dir + "/pong-listener.log", true);
  if (flying) {
    const int rc = run_flights(one_way, domain, env, dir);
    std::filesystem::remove_all(dir);
    return rc;
  }
  const DdsperfRtt ddsperf = ddsperf_rtt(domain + 1, quick ? 5 : 20, dir);
  const std::vector<double> udp = udp_rtt(quick ? 500 : 5000);
  // The DDS floor of the 10- and 100-drone rounds: the same processes and samples, nothing computed.
  std::vector<swarm::bench::FloorNumbers> floors;
  for (const auto& [drones, per, rounds] : {std::tuple{10, 1, 200}, std::tuple{100, 10, 60}})
    floors.push_back(swarm::bench::round_floor(kBin + "/dds_round_latency", drones, per, 4, rounds, domain, env, dir));
  // A floor that did not finish fails the run and keeps its logs (floor-*.log).
  auto finish = [&] {
    if (std::any_of(floors.begin(), floors.end(), [](const auto& f) { return !f.ok; })) {
      std::cout << "a floor did not finish: logs kept in " << dir << "\n";
      return 1;
    }
    std::filesystem::remove_all(dir);
    return 0;
  };
  const double rtt_p50_us = 2.0 * percentile(one_way, 0.5);  // ours, against ddsperf's round trip
  const double listener_rtt_p50_us = 2.0 * percentile(one_way_listener, 0.5);
  const double udp_p50_us = percentile(udp, 0.5);
  if (floor_only) {
    std::cout << fmt::format("round trip p50: ours {:.1f} us (from the listener {:.1f} us), ddsperf's {:.1f} us, bare UDP {:.1f} us\n", rtt_p50_us,
                             listener_rtt_p50_us, ddsperf.p50_us, udp_p50_us);
    for (const swarm::bench::FloorNumbers& f : floors)
      std::cout << fmt::format("floor {:>4} drones ({} per process): p50 {:.2f} ms, p99 {:.2f} ms, {:.1f} rounds/s, CPU/drone/round {:.3f} ms{}\n", f.drones,
                               f.per_process, f.p50_ms, f.p99_ms, f.rounds_per_s, f.cpu_ms_per_drone_round, f.ok ? "" : " (did not finish)");
    return finish();
  }
  // Each mission without and with the recorder, interleaved so that both see the same machine.
  std::vector<MissionNumbers> runs;
  for (const auto& [scenario, drones, per] : {std::tuple{"latency-10.textproto", 10, 1}, std::tuple{"latency-100.textproto", 100, 10}})
    for (bool record : {false, true}) runs.push_back(mission(scenario, drones, per, domain, env, dir, record));
  // 1000 drones on this host: 10 processes of 100, without the recorder.
  runs.push_back(mission(quick ? "latency-1000-quick.textproto" : "latency-1000.textproto", 1000, 100, domain, env, dir, false));
  // Secure: a PKI with an identity per process, as `swarmctl run --secure` makes one.
  if (secure)
    for (const auto& [scenario, drones, per] : {std::tuple{"latency-10.textproto", 10, 1}, std::tuple{"latency-100.textproto", 100, 10}}) {
      const std::string pki = fmt::format("{}/pki-{}", dir, drones);
      const std::string cmd = fmt::format("'{}/deploy/security/make-pki.sh' --dir '{}' --drones {} --per-process {} > '{}.log' 2>&1", kSource, pki,
                                          drones, per, pki);
      if (std::system(cmd.c_str()) != 0) {
        std::cerr << "dds_round_latency: make-pki.sh failed, see " << pki << ".log\n";
        return 1;
      }
      auto with = env;
      with["SWARM_SECURITY_DIR"] = pki;
      runs.push_back(mission(scenario, drones, per, domain, with, dir, false));
    }

  std::cout << fmt::format("bare Fast DDS ping-pong (2 processes, reliable, loopback profile): one-way p50 {:.1f} us, p99 {:.1f} us ({} samples)\n",
                           percentile(one_way, 0.5), percentile(one_way, 0.99), one_way.size());
  if (ddsperf.ran)
    std::cout << fmt::format("ddsperf ping-pong (Cyclone DDS, loopback): round trip p50 {:.1f} us, p99 {:.1f} us ({} round trips); ours {:.1f} us: {:.2f}x\n",
                             ddsperf.p50_us, ddsperf.p99_us, ddsperf.roundtrips, rtt_p50_us, rtt_p50_us / ddsperf.p50_us);
  else
    std::cout << "ddsperf not found (Debian cyclonedds-tools): no floor measured\n";
  if (udp.empty())
    std::cout << "bare UDP ping-pong on 127.0.0.1: did not run (a socket, bind or fork failed, or a datagram was lost)\n";
  else
    std::cout << fmt::format("bare UDP ping-pong on 127.0.0.1 (2 processes, no middleware): round trip p50 {:.1f} us, p99 {:.1f} us ({} round trips); "
                             "ours {:.2f}x, ddsperf's {:.2f}x\n",
                             udp_p50_us, percentile(udp, 0.99), udp.size(), rtt_p50_us / udp_p50_us, ddsperf.ran ? ddsperf.p50_us / udp_p50_us : 0.0);
  std::cout << fmt::format("the same, each ping written from the pong's listener (no thread hand-off): one-way p50 {:.1f} us, p99 {:.1f} us{}\n",
                           percentile(one_way_listener, 0.5), percentile(one_way_listener, 0.99),
                           ddsperf.ran ? fmt::format("; round trip {:.2f}x ddsperf's", listener_rtt_p50_us / ddsperf.p50_us) : "");
  std::cout << fmt::format("{:>7} {:>10} {:>9} {:>7} {:>10} {:>10} {:>10} {:>9} {:>16} {:>14} {:>15} {:>15} {:>22} {:>10} {:>7} {:>10} {:>9} {:>19}\n", "drones", "drones/pr", "recorder",
                           "rounds", "p50 (ms)", "p99 (ms)", "mean (ms)", "rounds/s", "CPU/drone/round", "RSS/drone (MB)", "RSS/process (MB)",
                           "RSS total (MB)", "recording (kB, CPU s)", "UDP drops", "secure", "start (ms)", "plan p50", "after plan p50/p99");
  for (const MissionNumbers& n : runs)
    std::cout << fmt::format("{:>7} {:>10} {:>9} {:>7} {:>10.2f} {:>10.2f} {:>10.2f} {:>9.2f} {:>13.3f} ms {:>14.1f} {:>15.1f} {:>15.1f} {:>22} {:>10} {:>7} {:>10.0f} {:>9.2f} {:>9.2f} / {:>7.2f}\n", n.drones,
                             n.per_process, n.recorded ? "yes" : "no", n.rounds, n.p50_ms, n.p99_ms, n.mean_ms, n.rounds_per_s, n.cpu_ms_per_drone_round,
                             n.rss_mb_per_drone, n.rss_mb_per_process, n.rss_mb_total, n.recorded ? fmt::format("{:.1f}, {:.2f}", static_cast<double>(n.recorded_bytes) / 1024.0, n.recorder_cpu_s) : "-", n.udp_drops,
                             n.secure ? "yes" : "no", n.start_ms, n.plan_p50_ms, n.from_schedule_p50_ms, n.from_schedule_p99_ms);
  const double hop_ms = percentile(one_way, 0.5) / 1000.0;
  std::cout << "the DDS floor of a round (the same processes, topics, QoS and samples; nothing computed), against the missions above:\n";
  std::cout << fmt::format("{:>7} {:>10} {:>7} {:>10} {:>10} {:>10} {:>9} {:>16} {:>18} {:>18} {:>20}\n", "drones", "drones/pr", "rounds", "p50 (ms)", "p99 (ms)",
                           "mean (ms)", "rounds/s", "CPU/drone/round", "p50 / one-way hop", "mission / floor", "after plan / floor");
  for (const swarm::bench::FloorNumbers& f : floors) {
    const auto m = std::find_if(runs.begin(), runs.end(), [&](const MissionNumbers& n) { return n.drones == f.drones && !n.recorded && !n.secure; });
    std::cout << fmt::format("{:>7} {:>10} {:>7} {:>10.2f} {:>10.2f} {:>10.2f} {:>9.2f} {:>13.3f} ms {:>17.1f}x {:>17.2f}x {:>19.2f}x{}\n", f.drones, f.per_process,
                             f.rounds, f.p50_ms, f.p99_ms, f.mean_ms, f.rounds_per_s, f.cpu_ms_per_drone_round, f.p50_ms / hop_ms,
                             m != runs.end() && f.p50_ms > 0 ? m->p50_ms / f.p50_ms : 0.0,
                             m != runs.end() && f.p50_ms > 0 ? m->from_schedule_p50_ms / f.p50_ms : 0.0, f.ok ? "" : "  (did not finish: see floor-*.log)");
  }
  nlohmann::ordered_json j;
  j["ping_one_way_us"] = {{"p50", percentile(one_way, 0.5)}, {"p99", percentile(one_way, 0.99)}, {"samples", one_way.size()}};
  j["ping_listener_one_way_us"] = {{"p50", percentile(one_way_listener, 0.5)}, {"p99", percentile(one_way_listener, 0.99)}, {"samples", one_way_listener.size()}};
  j["udp_rtt_us"] = {{"p50", udp_p50_us}, {"p99", percentile(udp, 0.99)}, {"roundtrips", udp.size()}};
  if (ddsperf.ran) {
    j["ddsperf_rtt_us"] = {{"p50", ddsperf.p50_us}, {"p99", ddsperf.p99_us}, {"roundtrips", ddsperf.roundtrips}};
    j["hop_rtt_ratio"] = rtt_p50_us / ddsperf.p50_us;
    j["hop_rtt_ratio_listener"] = listener_rtt_p50_us / ddsperf.p50_us;
  }
  for (const MissionNumbers& n : runs)
    j[fmt::format("mission_{}{}{}", n.drones, n.recorded ? "_recorded" : "", n.secure ? "_secure" : "")] = {
        {"drones_per_process", n.per_process}, {"rounds", n.rounds}, {"p50_ms", n.p50_ms}, {"p99_ms", n.p99_ms}, {"mean_ms", n.mean_ms},
        {"cpu_ms_per_drone_round", n.cpu_ms_per_drone_round}, {"rss_mb_per_drone", n.rss_mb_per_drone}, {"rss_mb_per_process", n.rss_mb_per_process},
        {"recording_bytes", n.recorded_bytes}, {"recorded_samples", n.recorded_samples}, {"recorder_dropped", n.recorder_dropped}, {"recorder_cpu_s", n.recorder_cpu_s}, {"rounds_per_s", n.rounds_per_s},
        {"rss_mb_total", n.rss_mb_total}, {"udp_drops", n.udp_drops}, {"start_ms", n.start_ms}, {"plan_p50_ms", n.plan_p50_ms},
        {"from_schedule_p50_ms", n.from_schedule_p50_ms}, {"from_schedule_p99_ms", n.from_schedule_p99_ms}};
  for (const swarm::bench::FloorNumbers& f : floors)
    j[fmt::format("floor_{}", f.drones)] = {{"drones_per_process", f.per_process}, {"rounds", f.rounds},      {"p50_ms", f.p50_ms},
                                            {"p99_ms", f.p99_ms},                {"mean_ms", f.mean_ms},    {"rounds_per_s", f.rounds_per_s},
                                            {"cpu_ms_per_drone_round", f.cpu_ms_per_drone_round}, {"finished", f.ok}};
  std::cout << j.dump() << "\n";
  return finish();
}
