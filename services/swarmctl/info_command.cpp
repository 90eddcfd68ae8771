#include "info_command.hpp"

#include "channels.hpp"
#include "msg_json.hpp"
#include "recording_convert.hpp"
#include "swarm/recording/recording_file.hpp"

#include <fmt/format.h>

#include <map>
#include <ostream>

namespace swarm::cli {

nlohmann::ordered_json record_sample_json(const recording::Record& r) {
  nlohmann::ordered_json j = nullptr;
  for_each_channel([&](const auto& c) {
    if ((r.*c.has)()) j = to_json(from_proto((r.*c.get)()));
  });
  return j;
}

int run_info(const std::string& path, bool samples, bool json, bool salvage, std::ostream& out, std::ostream& err) {
  recording::RecordingReader reader(path, salvage);
  if (reader.error()) {  // before any sample: not a recording (or an unreadable header)
    err << "swarmctl info: " << *reader.error() << "\n";
    return 2;
  }
  const auto& h = reader.header();
  std::map<std::string, long> per_topic;
  long first_ns = -1, last_ns = -1;
  recording::Record r;
  while (reader.next(r)) {
    ++per_topic[r.topic()];
    if (first_ns < 0) first_ns = r.receive_ns();
    last_ns = r.receive_ns();
    if (samples) {
      nlohmann::ordered_json line{{"receive_ns", r.receive_ns()}, {"topic", r.topic()}, {"sample", record_sample_json(r)}};
      out << line.dump() << "\n";
    }
  }
  const double span_s = first_ns < 0 ? 0.0 : static_cast<double>(last_ns - first_ns) * 1e-9;
  if (!samples) {
    if (json) {
      nlohmann::ordered_json j{{"path", path},
                               {"version", h.version()},
                               {"domain", h.domain()},
                               {"recorder", h.recorder()},
                               {"start_unix_ns", h.start_unix_ns()},
                               {"records", reader.records()},
                               {"span_s", span_s},
                               {"bytes", reader.offset()},
                               {"truncated", reader.truncated()},
                               {"error", reader.error() ? nlohmann::ordered_json(*reader.error()) : nlohmann::ordered_json(nullptr)},
                               {"topics", per_topic}};
      if (salvage) {
        nlohmann::ordered_json damage = nlohmann::ordered_json::array();
        for (const auto& d : reader.damage()) damage.push_back({{"offset", d.offset}, {"kind", d.kind}, {"skipped_bytes", d.skipped_bytes}});
        j["damage"] = damage;
      }
      out << j.dump() << "\n";
    } else {
      out << fmt::format("{}: recording v{} of domain {} by \"{}\"\n", path, h.version(), h.domain(), h.recorder());
      out << fmt::format("  {} samples over {:.3f} s, {} bytes\n", reader.records(), span_s, reader.offset());
      for (const auto& [topic, n] : per_topic) out << fmt::format("  {:<28} {}\n", topic, n);
      for (const auto& d : reader.damage())
        out << fmt::format("  damaged at byte {}: {}, {} bytes skipped\n", d.offset, d.kind, d.skipped_bytes);
      out << "  " << reader.summary() << "\n";
    }
  }
  if (!reader.damage().empty()) {
    err << fmt::format("swarmctl info: salvaged: {} damaged stretch(es) skipped\n", reader.damage().size());
    return 1;  // read what could be read; the file is still damaged
  }
  if (reader.error()) {
    err << "swarmctl info: " << *reader.error() << "\n";
    return 1;
  }
  if (reader.truncated()) err << "swarmctl info: warning: " << reader.summary() << "\n";
  return 0;
}

}  // namespace swarm::cli
