#include "observe_command.hpp"

#include "channels.hpp"
#include "msg_json.hpp"
#include "recorder.hpp"
#include "run_command.hpp"
#include "swarm/dds/convert.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/shutdown.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdlib>
#include <ostream>

namespace swarm::cli {
namespace {

using Clock = std::chrono::steady_clock;

void use_profile(const ObserveOptions& o) {
  if (!o.profile.empty()) {
    ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", o.profile.c_str(), 1);
    return;
  }
  const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  if (env && *env) return;
  if (const std::string p = default_profile(); !p.empty()) ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", p.c_str(), 1);
}

// `identity`: its role in secure mode (make-pki.sh): observer reads swarm/*, recorder also sim/*.
std::unique_ptr<dds::Participant> observer(const ObserveOptions& o, const char* name, const char* identity = "observer",
                                           std::optional<std::chrono::milliseconds> lease = std::nullopt) {
  use_profile(o);
  dds::ParticipantOptions po;
  po.domain = dds::resolve_domain(o.domain);
  po.name = name;
  po.user_data = "swarmctl";
  po.lease = lease;
  po.identity = identity;
  return std::make_unique<dds::Participant>(po);
}

void print_status(const msg::FormationStatus& s, std::ostream& out) {
  out << fmt::format("round {}  phase {}  emissions {}  max estimated error {:.3e} m  unlocated {}  outliers {}{}\n", s.round(),
                     dds::phase_name(s.phase()), s.emissions_total(), s.max_estimated_error_m(), s.unlocated(), s.outliers(),
                     s.converged() ? "  converged" : "");
  out << fmt::format("integrity: {} alerts  {} unavailable  re-acquired [{}]\n", s.alerts(), s.unavailable(), fmt::join(s.reacquired(), " "));
  out << fmt::format("{:>6}  {:<10} {:>12} {:>12} {:>14} {:>10} {:<11}\n", "drone", "state", "x (m)", "y (m)", "est. error (m)", "PL (m)", "integrity");
  for (const auto& d : s.drones())
    out << fmt::format("{:>6}  {:<10} {:>12.4f} {:>12.4f} {:>14.3e} {:>10} {:<11}\n", fmt::format("FY{:02d}", d.drone()), dds::state_name(d.state()),
                       d.estimate().x(), d.estimate().y(), d.estimated_error_m(), d.assessed() ? fmt::format("{:.3f}", d.protection_level_m()) : "-",
                       d.assessed() ? dds::integrity_name(d.integrity()) : "-");
}

}  // namespace

int run_status(const ObserveOptions& o, std::ostream& out, std::ostream& err) {
  dds::EventLoop loop;
  dds::SignalWatcher watcher([&](int) { loop.stop(); });
  std::optional<msg::FormationStatus> latest;
  auto p = observer(o, "swarmctl status");
  p->reader(dds::kFormationStatus, [&](const msg::FormationStatus& s, const auto&) {
    loop.post([&, s] {
      latest = s;
      loop.stop();
    });
  });
  loop.run_until(Clock::now() + std::chrono::milliseconds(static_cast<long>(o.wait_s * 1000)));
  p.reset();
  if (!latest) {
    err << fmt::format("swarmctl status: no formation status on domain {} within {} s\n", dds::resolve_domain(o.domain), o.wait_s);
    return 1;
  }
  if (o.json) out << to_json(*latest).dump() << "\n";
  else print_status(*latest, out);
  return 0;
}

int run_echo(const std::string& topic, const ObserveOptions& o, std::ostream& out, std::ostream& err) {
  dds::EventLoop loop;
  dds::SignalWatcher watcher([&](int) { loop.stop(); });
  long seen = 0;
  auto p = observer(o, "swarmctl echo");
  auto print = [&](const auto& sample) {
    auto line = to_json(sample).dump();
    loop.post([&, line = std::move(line)] {
      out << line << "\n" << std::flush;
      if (++seen == o.count) loop.stop();
    });
  };
  bool known = false;
  for_each_channel([&](const auto& c) {
    if (topic != c.topic.name) return;
    p->reader(c.topic, [print](const auto& sample, const auto&) { print(sample); });
    known = true;
  });
  if (!known) {
    err << fmt::format("swarmctl echo: unknown topic '{}' ({})\n", topic, channel_names());
    return 2;
  }
  const auto until = o.wait_s > 0 ? Clock::now() + std::chrono::milliseconds(static_cast<long>(o.wait_s * 1000)) : Clock::time_point::max();
  loop.run_until(until);
  p.reset();
  return seen > 0 ? 0 : 1;
}


int run_record(const std::string& output, const std::string& scenario_path, const ObserveOptions& o, std::ostream& out, std::ostream& err) {
  dds::EventLoop loop;
  dds::SignalWatcher watcher([&](int) { loop.stop(); });
  // A short lease: should the recorder die, writers stop waiting for its acknowledgements quickly.
  auto p = observer(o, "swarmctl record", "recorder", dds::kLivelinessLease);
  const int domain = dds::resolve_domain(o.domain);
  std::unique_ptr<Recorder> recorder;
  try {
    recorder = std::make_unique<Recorder>(*p, output, domain, "swarmctl record", scenario_path);
  } catch (const std::exception& e) {
    err << "swarmctl record: " << e.what() << "\n";
    return 2;
  }
  err << fmt::format("swarmctl record: domain {} to {} ({})\n", domain, output,
                     o.wait_s > 0 ? fmt::format("for {} s", o.wait_s) : std::string("until Ctrl-C"));
  const auto until = o.wait_s > 0 ? Clock::now() + std::chrono::milliseconds(static_cast<long>(o.wait_s * 1000)) : Clock::time_point::max();
  loop.run_until(until);
  p.reset();  // no sample arrives after this
  out << fmt::format("recorded {} samples to {}: {}{}\n", recorder->records(), output, topic_counts(recorder->per_topic()),
                     recorder->failed_writes() ? fmt::format(" ({} writes FAILED)", recorder->failed_writes()) : "");
  if (recorder->failed_writes()) return 2;
  return recorder->records() > 0 ? 0 : 1;
}

}  // namespace swarm::cli
