#include "round_floor.hpp"

#include "child_process.hpp"
#include "process_stats.hpp"

#include "swarm/dds/convert.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/shutdown.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <mutex>
#include <iostream>
#include <set>
#include <thread>

namespace swarm::bench {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
constexpr int kWarmup = 20;

struct Args {
  std::string role;
  int domain = 0, drones = 0, per_process = 1, emitters = 4, rounds = 0, first = 0;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string key = argv[k], value = argv[k + 1];
    if (key == "--floor-role") a.role = value;
    else if (key == "--domain") a.domain = std::stoi(value);
    else if (key == "--drones") a.drones = std::stoi(value);
    else if (key == "--per-process") a.per_process = std::stoi(value);
    else if (key == "--emitters") a.emitters = std::stoi(value);
    else if (key == "--rounds") a.rounds = std::stoi(value);
    else if (key == "--first") a.first = std::stoi(value);
  }
  return a;
}

int processes(const Args& a) { return (a.drones + a.per_process - 1) / a.per_process; }

// The origin and emitters − 1 others, rotating with the round (the services' policy picks its own).
std::vector<std::int32_t> emitters_of(const Args& a, std::uint32_t round) {
  std::vector<std::int32_t> out{0};
  for (int i = 0; i + 1 < a.emitters; ++i) out.push_back(1 + static_cast<std::int32_t>((round * (a.emitters - 1) + i) % (a.drones - 1)));
  return out;
}

// An entry per drone of a round's sample (its commands, its estimates), as the services write them.
template <class Entry>
std::vector<Entry> per_drone(int drones, std::uint32_t round) {
  std::vector<Entry> out(static_cast<std::size_t>(drones));
  for (int id = 0; id < drones; ++id) {
    out[static_cast<std::size_t>(id)].drone(id);
    out[static_cast<std::size_t>(id)].round(round);
  }
  return out;
}

// The signal an emitter's announcement and simulated emission carry (the services draw theirs).
std::uint32_t signal_of(int drone) { return static_cast<std::uint32_t>(drone + 1); }

// A participant as the services make one, its loop stopped by SIGINT/SIGTERM.
struct Node {
  explicit Node(const Args& a, const std::string& name, bool lease) : watcher([this](int) { loop.stop(); }), participant(options(a, name, lease)) {}
  static dds::ParticipantOptions options(const Args& a, const std::string& name, bool lease) {
    dds::ParticipantOptions po;
    po.domain = a.domain;
    po.name = name;
    if (lease) po.lease = dds::kLivelinessLease;
    return po;
  }
  // A sample's work: posted to the logic thread as the services do, or (SWARM_FLOOR_IN_LISTENER=1)
  // done at once on Fast DDS's thread, under a lock (a local write re-enters a listener).
  void handle(std::function<void()> work) {
    if (!in_listener) return loop.post(std::move(work));
    {
      std::lock_guard lock(mutex);
      if (closing) return;  // the role's state is going away (it was declared after this node)
      work();
    }
    if (wake) loop.post([] {});  // the hub's main thread re-checks what it waits for
  }
  // Before a role returns: no sample's work runs any more (listener mode runs it on Fast DDS's threads).
  void close() {
    std::lock_guard lock(mutex);
    closing = true;
  }
  // A role started by the benchmark stops with it (the launcher puts each child in a group of its
  // own, so a killed benchmark would otherwise leave them running).
  [[nodiscard]] bool orphaned() const { return ::getppid() != parent; }
  bool wake = false;
  bool closing = false;
  pid_t parent = ::getppid();
  bool in_listener = std::getenv("SWARM_FLOOR_IN_LISTENER") != nullptr;
  std::recursive_mutex mutex;
  dds::EventLoop loop;
  dds::SignalWatcher watcher;
  dds::Participant participant;
};

int hub(const Args& a) {
  Node node(a, "floor hub", false);
  node.wake = true;
  auto schedules = node.participant.writer(dds::kEmitterSchedule);
  auto commands = node.participant.writer(dds::kMotionCommands);
  std::uint32_t round = 0;
  bool mustered = false, finished = false;
  Clock::time_point t0, first_end, last_end;
  std::vector<double> ms;
  auto start_round = [&] {
    msg::EmitterSchedule s;
    s.round(++round);
    s.emitters(emitters_of(a, round));
    for (int id = 0; id < a.drones; ++id) {
      msg::DronePrior p;
      p.drone(id);
      p.trusted(id == 0);
      s.participants().push_back(p);
    }
    s.stamp_ns(dds::now_ns());
    t0 = Clock::now();
    schedules.write(s);
  };
  auto on_estimates = [&](std::uint32_t r) {
    if (r == 0) mustered = true;
    if (r == 0 || r != round || finished) return;
    const auto end = Clock::now();
    if (static_cast<int>(round) > kWarmup) {
      ms.push_back(std::chrono::duration<double, std::milli>(end - t0).count());
      if (ms.size() == 1) first_end = end;
      last_end = end;
    }
    msg::MotionCommands c;
    c.round(round);
    c.commands(per_drone<msg::MotionCommand>(a.drones, round));
    c.stamp_ns(dds::now_ns());
    commands.write(c);
    if (static_cast<int>(round) >= kWarmup + a.rounds) finished = true;
    else start_round();
  };
  node.participant.reader(dds::kPositionEstimates, [&](const msg::PositionEstimates& e, const auto&) { node.handle([&, e] { on_estimates(e.round()); }); });
  node.participant.reader(dds::kEmitterAnnouncement, [&](const msg::EmitterAnnouncement& m, const auto&) { node.handle([m] {}); });
  msg::EmitterSchedule muster;
  muster.stamp_ns(dds::now_ns());
  schedules.write(muster);
  const auto until = Clock::now() + 120s;
  const int readers = processes(a);
  // In slices: the matches and the acknowledgement post nothing that would wake the loop.
  auto wait_for = [&](const std::function<bool()>& done) {
    while (!done() && Clock::now() < until && !node.loop.stopped()) node.loop.run_until(std::min(until, Clock::now() + 20ms), done);
  };
  // Round 1 once the solver answered every process's muster and every reader of ours is matched.
  // Acknowledged: every schedule reader matched us from its side too (discovery is two-sided; the
  // formation's muster waits for the same).
  auto ready = [&] {
    std::lock_guard lock(node.mutex);
    return mustered && commands.matched() >= readers && schedules.matched() >= readers + 1 && schedules.wait_acknowledged(0ms);
  };
  wait_for(ready);
  if (ready()) {
    node.loop.run_until(Clock::now() + 200ms);
    {
      std::lock_guard lock(node.mutex);
      start_round();
    }
    wait_for([&] {
      std::lock_guard lock(node.mutex);
      return finished;
    });
  }
  node.close();
  if (!finished) {
    std::cerr << fmt::format("floor hub: stopped in round {} (mustered {}, commands matched {}, schedules matched {} of {})\n", round, mustered,
                             commands.matched(), schedules.matched(), readers + 1);
    return 1;
  }
  nlohmann::json j;
  j["ms"] = ms;
  j["seconds"] = std::chrono::duration<double>(last_end - first_end).count();
  std::cout << j.dump() << std::endl;
  return 0;
}

int solver(const Args& a) {
  Node node(a, "floor solver", false);
  auto estimates = node.participant.writer(dds::kPositionEstimates);
  std::set<int> mustered;
  bool answered = false;
  std::map<std::uint32_t, std::set<int>> heard;
  const std::size_t listeners = static_cast<std::size_t>(a.drones - a.emitters);
  auto write = [&](std::uint32_t round) {
    msg::PositionEstimates e;
    e.round(round);
    if (round > 0) e.estimates(per_drone<msg::PositionEstimate>(a.drones, round));
    e.stamp_ns(dds::now_ns());
    estimates.write(e);
  };
  // The muster's answer, once every drone process mustered and the hub's reader is matched.
  auto answer_muster = [&] {
    if (answered || static_cast<int>(mustered.size()) < processes(a) || estimates.matched() < 1) return;
    answered = true;
    write(0);
  };
  auto on_measurement = [&](int receiver, std::uint32_t round) {
    if (round == 0) {
      mustered.insert(receiver);
      answer_muster();
      return;
    }
    auto& h = heard[round];
    h.insert(receiver);
    if (h.size() == listeners) {
      write(round);
      heard.erase(heard.begin(), heard.upper_bound(round));
    }
  };
  node.participant.reader(dds::kBearingMeasurement, [&](const msg::BearingMeasurement& m, const auto&) {
    node.handle([&, m] { on_measurement(m.receiver(), m.round()); });
  });
  node.participant.reader(dds::kEmitterSchedule, [&](const msg::EmitterSchedule& s, const auto&) { node.handle([s] {}); });
  node.participant.reader(dds::kEmitterAnnouncement, [&](const msg::EmitterAnnouncement& m, const auto&) { node.handle([m] {}); });
  std::pair<std::uint32_t, Clock::time_point> incomplete{0, Clock::now()};  // the newest round waited for, since when
  while (node.loop.run_until(Clock::now() + 100ms) && !node.orphaned()) {
    std::lock_guard lock(node.mutex);
    if (!heard.empty() && heard.rbegin()->first != incomplete.first) incomplete = {heard.rbegin()->first, Clock::now()};
    if (!heard.empty() && Clock::now() - incomplete.second > 1s)
      std::cerr << fmt::format("floor solver: round {} has {} of {} listeners\n", heard.rbegin()->first, heard.rbegin()->second.size(), listeners);
    answer_muster();  // the match may come after the last muster
  }
  node.close();
  return 0;
}

int drones(const Args& a) {
  const int last = std::min(a.drones, a.first + a.per_process) - 1;
  Node node(a, fmt::format("floor drones {}-{}", a.first, last), true);
  auto emissions = node.participant.writer(dds::kEmission);
  auto announcements = node.participant.writer(dds::kEmitterAnnouncement);
  auto measurements = node.participant.writer(dds::kBearingMeasurement);
  std::uint32_t scheduled = 0;
  bool muster_heard = false;  // the round-0 schedule arrived: our schedule reader is matched
  std::vector<std::int32_t> emitters;
  std::map<std::uint32_t, std::size_t> signals;
  std::uint32_t measured = 0;
  auto is_emitter = [&](int id) { return std::find(emitters.begin(), emitters.end(), id) != emitters.end(); };
  // SWARM_FLOOR_SIGNAL_OFF_PATH=1: listeners measure on the schedule, not waiting for the simulated
  // signals (still written): the round of a real swarm, whose signals are radio, not DDS samples.
  const bool wait_for_signals = std::getenv("SWARM_FLOOR_SIGNAL_OFF_PATH") == nullptr;
  auto try_measure = [&] {
    if (scheduled == 0 || measured == scheduled || (wait_for_signals && signals[scheduled] < emitters.size())) return;
    measured = scheduled;
    for (int id = a.first; id <= last; ++id) {
      if (is_emitter(id)) continue;
      msg::BearingMeasurement m;
      m.receiver(id);
      m.round(scheduled);
      for (std::size_t i = 0; i < emitters.size(); ++i)
        for (std::size_t j = i + 1; j < emitters.size(); ++j) {
          msg::SignalPairAngle p;
          p.signal_a(signal_of(emitters[i]));
          p.signal_b(signal_of(emitters[j]));
          p.rad(1.0);
          m.angles().push_back(p);
        }
      m.stamp_ns(dds::now_ns());
      measurements.write(m);
    }
    signals.erase(signals.begin(), signals.upper_bound(scheduled));
  };
  auto on_schedule = [&](const msg::EmitterSchedule& s) {
    if (s.round() <= scheduled && s.round() != 0) return;
    scheduled = s.round();
    emitters = s.emitters();
    muster_heard = true;
    if (scheduled == 0) return;
    for (int id = a.first; id <= last; ++id) {
      if (!is_emitter(id)) continue;
      msg::EmitterAnnouncement n;
      n.round(scheduled);
      n.signal(signal_of(id));
      n.emitter(id);
      n.stamp_ns(dds::now_ns());
      announcements.write(n);
      msg::GroundTruth g;
      g.drone(id);
      g.round(scheduled);
      g.emitting(true);
      g.signal(signal_of(id));
      g.stamp_ns(dds::now_ns());
      emissions.write(g);
    }
    try_measure();
  };
  node.participant.reader(dds::kEmitterSchedule, [&](const msg::EmitterSchedule& s, const auto&) { node.handle([&, s] { on_schedule(s); }); });
  node.participant.reader(dds::kEmission, [&](const msg::GroundTruth& g, const auto&) {
    node.handle([&, g] {
      if (!g.emitting()) return;
      ++signals[g.round()];
      try_measure();
    });
  });
  node.participant.reader(dds::kMotionCommands, [&](const msg::MotionCommands& c, const auto&) { node.handle([c] {}); });
  const int peers = processes(a);
  // The muster: a round-0 measurement every 100 ms until round 1, once our writers see every reader.
  while (node.loop.run_until(Clock::now() + 100ms) && !node.orphaned()) {
    std::lock_guard lock(node.mutex);
    if (scheduled != 0 || !muster_heard || emissions.matched() < peers || announcements.matched() < 2 || measurements.matched() < 1) continue;
    msg::BearingMeasurement m;
    m.receiver(a.first);
    measurements.write(m);
  }
  node.close();
  return 0;
}

}  // namespace

int floor_role(int argc, char** argv) {
  dds::block_shutdown_signals();
  const Args a = parse(argc, argv);
  if (a.drones < a.emitters + 1 || a.emitters < 2) return 2;
  if (a.role == "hub") return hub(a);
  if (a.role == "solver") return solver(a);
  if (a.role == "drones") return drones(a);
  return 2;
}

FloorNumbers round_floor(const std::string& self, int drones, int per_process, int emitters, int rounds, int domain,
                         const std::map<std::string, std::string>& env, const std::string& dir) {
  FloorNumbers n;
  n.drones = drones;
  n.per_process = per_process;
  auto args = [&](const std::string& role) {
    return std::vector<std::string>{self, "--floor-role", role, "--domain", std::to_string(domain), "--drones", std::to_string(drones),
                                    "--per-process", std::to_string(per_process), "--emitters", std::to_string(emitters), "--rounds",
                                    std::to_string(rounds)};
  };
  std::vector<std::unique_ptr<cli::ChildProcess>> ps;
  ps.push_back(std::make_unique<cli::ChildProcess>(args("solver"), env, dir + "/floor-solver.log"));
  std::vector<cli::ChildProcess*> agents;
  for (int k = 0; k < drones; k += per_process) {
    auto a = args("drones");
    a.insert(a.end(), {"--first", std::to_string(k)});
    ps.push_back(std::make_unique<cli::ChildProcess>(a, env, fmt::format("{}/floor-drones-{}.log", dir, k)));
    agents.push_back(ps.back().get());
  }
  const std::string out = dir + "/floor-hub.out";
  cli::ChildProcess hub(args("hub"), env, dir + "/floor-hub.log", out);
  const auto until = Clock::now() + 150s;
  std::optional<int> rc;
  while (!(rc = hub.poll()) && Clock::now() < until) std::this_thread::sleep_for(20ms);
  double cpu = 0;
  for (cli::ChildProcess* p : agents) cpu += usage(p->pid()).cpu_s;
  for (auto it = ps.rbegin(); it != ps.rend(); ++it) (*it)->stop();
  if (!rc || *rc != 0) return n;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("ms")) return n;
  const std::vector<double> ms = j["ms"].get<std::vector<double>>();
  n.rounds = static_cast<int>(ms.size());
  n.p50_ms = percentile(ms, 0.5);
  n.p99_ms = percentile(ms, 0.99);
  n.mean_ms = mean(ms);
  const double seconds = j["seconds"].get<double>();
  if (seconds > 0 && ms.size() >= 2) n.rounds_per_s = static_cast<double>(ms.size() - 1) / seconds;
  n.cpu_ms_per_drone_round = 1000.0 * cpu / drones / (rounds + kWarmup);
  n.ok = n.rounds == rounds;
  return n;
}

}  // namespace swarm::bench
