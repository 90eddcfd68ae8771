#include "observe_command.hpp"

#include "recorder.hpp"
#include "sample_json.hpp"
#include "swarm/recording/cdr_json.hpp"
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
  if (o.json) out << sample_json(dds::kFormationStatus, *latest).dump() << "\n";
  else print_status(*latest, out);
  return 0;
}

int run_echo(const std::string& topic, const ObserveOptions& o, std::ostream& out, std::ostream& err) {
  dds::EventLoop loop;
  dds::SignalWatcher watcher([&](int) { loop.stop(); });
  long seen = 0, undecoded = 0;
  bool known = false;
  std::unique_ptr<dds::Participant> p;
  dds::for_each_topic([&](const auto& t) {
    if (topic != t.name) return;
    known = true;
    p = observer(o, "swarmctl echo");
    // The sample's bytes, decoded with swarm.idl (sample_json.hpp) off the DDS thread.
    p->raw_reader(t, [&, type = dds::type_name(t)](const dds::RawSample& s, const auto&) {
      loop.post([&, type, cdr = s.cdr] {
        try {
          out << sample_json(type, cdr).dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n" << std::flush;
        } catch (const recording::DecodeError& e) {
          if (undecoded++ == 0) err << fmt::format("swarmctl echo: a sample of {} does not decode: {}\n", topic, e.what());
          return;
        }
        if (++seen == o.count) loop.stop();
      });
    });
  });
  if (!known) {
    err << fmt::format("swarmctl echo: unknown topic '{}' ({})\n", topic, dds::topic_names());
    return 2;
  }
  const auto until = o.wait_s > 0 ? Clock::now() + std::chrono::milliseconds(static_cast<long>(o.wait_s * 1000)) : Clock::time_point::max();
  loop.run_until(until);
  p.reset();
  return seen > 0 ? 0 : 1;
}

int run_echo_recording(const std::string& path, const std::string& topic, const RecordingRange& range, long count, std::ostream& out,
                       std::ostream& err) {
  OpenRecording file;
  try {
    RecordingRange r = range;
    r.topics = {topic};
    file = open_recording(path, r);
  } catch (const std::exception& e) {
    err << "swarmctl echo: " << e.what() << "\n";
    return 2;
  }
  const auto& reader = file.reader;
  RecordingJson decode;
  long seen = 0, undecoded = 0;
  struct Enough {};
  try {
    reader->read(file.query, [&](const recording::Message& m) {
      try {
        out << decode(m).dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
      } catch (const recording::DecodeError& e) {
        if (undecoded++ == 0) err << fmt::format("swarmctl echo: {} message {} does not decode: {}\n", topic, m.header.sequence, e.what());
        return;
      }
      if (++seen == count) throw Enough{};
    });
  } catch (const Enough&) {
  } catch (const std::exception& e) {
    err << "swarmctl echo: " << e.what() << "\n";
    return 1;
  }
  if (undecoded) return 1;
  for (const auto& d : reader->damage()) {
    err << fmt::format("swarmctl echo: {} at byte {}: {}\n", path, d.offset, d.what);
    return 1;
  }
  return seen > 0 ? 0 : 1;
}

int run_record(const std::string& output, const std::string& scenario_path, recording::Compression compression, const ObserveOptions& o, std::ostream& out,
               std::ostream& err) {
  dds::EventLoop loop;
  dds::SignalWatcher watcher([&](int) { loop.stop(); });
  // A short lease: should the recorder die, writers stop waiting for its acknowledgements quickly.
  use_profile(o);
  const int domain = dds::resolve_domain(o.domain);
  std::unique_ptr<Recorder> recorder;
  try {
    recorder = std::make_unique<Recorder>(recorder_participant(domain, "swarmctl record"),
                                          RecorderOptions{.path = output, .recorder_name = "swarmctl record", .scenario_path = scenario_path, .compression = compression});
  } catch (const std::exception& e) {
    err << "swarmctl record: " << e.what() << "\n";
    return 2;
  }
  err << fmt::format("swarmctl record: domain {} to {} ({})\n", domain, output,
                     o.wait_s > 0 ? fmt::format("for {} s", o.wait_s) : std::string("until Ctrl-C"));
  const auto until = o.wait_s > 0 ? Clock::now() + std::chrono::milliseconds(static_cast<long>(o.wait_s * 1000)) : Clock::time_point::max();
  loop.run_until(until);
  try {
    recorder->close();
  } catch (const std::exception& e) {
    err << "swarmctl record: " << e.what() << "\n";
    return 2;
  }
  out << recording_report(*recorder) << "\n";
  if (recorder->failed_writes()) return 2;
  return recorder->records() > 0 ? 0 : 1;
}

}  // namespace swarm::cli
