#include "info_command.hpp"

#include "sample_json.hpp"
#include "swarm/recording/cdr_json.hpp"
#include "swarm/recording/salvage.hpp"

#include <fmt/format.h>

#include <ostream>
#include <set>

namespace swarm::cli {
namespace {

using J = nlohmann::ordered_json;

int salvage_file(const std::string& path, std::ostream& out, std::ostream& err) {
  recording::SalvageReport r;
  try {
    r = recording::salvage(path);
  } catch (const std::exception& e) {
    err << "swarmctl info: " << e.what() << "\n";
    return 2;
  }
  out << fmt::format("{}: salvaged {} messages from {} complete chunks ({} bytes, was {}){}\n", path, r.messages, r.chunks, r.bytes_after,
                     r.bytes_before, r.was_indexed ? "; it was indexed already" : "");
  if (r.cut_at) out << fmt::format("  the old file was cut at byte {}: the {} bytes after it (a chunk being written) are gone\n", *r.cut_at, r.bytes_before - *r.cut_at);
  for (const auto& d : r.damage) out << fmt::format("  skipped at byte {}: {}\n", d.offset, d.what);
  return r.damage.empty() ? 0 : 1;
}

J summary_json(const recording::McapReader& reader) {
  const auto& st = reader.statistics();
  J topics = J::object();
  for (const auto& [id, c] : reader.channels()) {
    const auto n = st.channel_message_counts.find(id);
    const auto s = reader.schemas().find(c.schema_id);
    topics[c.topic] = {{"messages", n == st.channel_message_counts.end() ? 0 : n->second},
                       {"schema", s == reader.schemas().end() ? "" : s->second.name},
                       {"encoding", c.message_encoding},
                       {"metadata", c.metadata}};
  }
  std::set<std::string> compression;
  std::uint64_t compressed = 0, uncompressed = 0;
  for (const auto& c : reader.chunk_indexes()) {
    compression.insert(c.compression.empty() ? "none" : c.compression);
    compressed += c.compressed_size;
    uncompressed += c.uncompressed_size;
  }
  J attachments = J::array();
  for (const auto& a : reader.attachments()) attachments.push_back({{"name", a.name}, {"media_type", a.media_type}, {"bytes", a.data.size()}});
  J metadata = J::object();
  for (const auto& m : reader.metadata()) metadata[m.name] = m.metadata;
  J damage = J::array();
  for (const auto& d : reader.damage()) damage.push_back({{"offset", d.offset}, {"what", d.what}});
  return {{"path", reader.path()},
          {"library", reader.header().library},
          {"profile", reader.header().profile},
          {"indexed", reader.indexed()},
          {"scan_reason", reader.scan_reason()},
          {"bytes", reader.file_bytes()},
          {"messages", st.message_count},
          {"start_ns", st.message_start_time},
          {"end_ns", st.message_end_time},
          {"span_s", st.message_count ? static_cast<double>(st.message_end_time - st.message_start_time) * 1e-9 : 0.0},
          {"chunks", st.chunk_count},
          {"compression", compression},
          {"chunk_bytes", compressed},
          {"chunk_bytes_uncompressed", uncompressed},
          {"topics", topics},
          {"attachments", attachments},
          {"metadata", metadata},
          {"cut_at", reader.cut_at() ? J(*reader.cut_at()) : J(nullptr)},
          {"damage", damage}};
}

void print_summary(const J& j, std::ostream& out) {
  out << fmt::format("{}: MCAP by {}, {} bytes, {}\n", j["path"].get<std::string>(), j["library"].get<std::string>(), j["bytes"].get<std::uint64_t>(),
                     j["indexed"].get<bool>() ? "indexed" : "NOT indexed (" + j["scan_reason"].get<std::string>() + "): scanned");
  for (const auto& [name, m] : j["metadata"].items())
    for (const auto& [k, v] : m.items()) out << fmt::format("  {}.{}: {}\n", name, k, v.get<std::string>());
  std::string compression;
  for (const auto& c : j["compression"]) compression += (compression.empty() ? "" : ", ") + c.get<std::string>();
  out << fmt::format("  {} messages over {:.3f} s in {} chunks ({}: {} bytes of {})\n", j["messages"].get<std::uint64_t>(), j["span_s"].get<double>(),
                     j["chunks"].get<std::uint64_t>(), compression.empty() ? "no chunks" : compression, j["chunk_bytes"].get<std::uint64_t>(),
                     j["chunk_bytes_uncompressed"].get<std::uint64_t>());
  for (const auto& [topic, t] : j["topics"].items())
    out << fmt::format("  {:<28} {:>8}  {}\n", topic, t["messages"].get<std::uint64_t>(), t["schema"].get<std::string>());
  for (const auto& a : j["attachments"])
    out << fmt::format("  attachment {} ({}, {} bytes)\n", a["name"].get<std::string>(), a["media_type"].get<std::string>(), a["bytes"].get<std::uint64_t>());
  if (!j["cut_at"].is_null()) out << fmt::format("  cut at byte {}: its last chunk was never completed\n", j["cut_at"].get<std::uint64_t>());
  for (const auto& d : j["damage"]) out << fmt::format("  damaged at byte {}: {}\n", d["offset"].get<std::uint64_t>(), d["what"].get<std::string>());
}

// Strings in a recording (topics, metadata, string fields) need not be UTF-8: shown with U+FFFD.
std::string dump(const J& j) { return j.dump(-1, ' ', false, J::error_handler_t::replace); }

}  // namespace

int run_info(const InfoOptions& o, std::ostream& out, std::ostream& err) {
  if (o.salvage) return salvage_file(o.path, out, err);
  if (!o.samples && (!o.range.topics.empty() || o.range.start_s || o.range.end_s)) {
    err << "swarmctl info: --topics, --start and --end select what --samples prints (the summary is the whole file's)\n";
    return 2;
  }
  OpenRecording file;
  try {
    file = open_recording(o.path, o.range);
  } catch (const std::exception& e) {
    err << "swarmctl info: " << e.what() << "\n";
    return 2;
  }
  const auto& reader = file.reader;
  const recording::Query& query = file.query;
  long undecoded = 0;
  if (o.samples) {
    RecordingJson decode;
    try {
      reader->read(query, [&](const recording::Message& m) {
        J line{{"log_time", m.header.log_time}, {"publish_time", m.header.publish_time}, {"topic", m.channel->topic}, {"sequence", m.header.sequence}};
        try {
          line["sample"] = decode(m);
        } catch (const recording::DecodeError& e) {
          if (undecoded++ == 0) err << fmt::format("swarmctl info: {} message {}: {}\n", m.channel->topic, m.header.sequence, e.what());
          line["sample"] = nullptr;
          line["error"] = e.what();
        }
        out << dump(line) << "\n";
      });
    } catch (const std::exception& e) {
      err << "swarmctl info: " << e.what() << "\n";
      return 1;
    }
  } else {
    try {
      const J j = summary_json(*reader);
      if (o.json) out << dump(j) << "\n";
      else print_summary(j, out);
    } catch (const std::exception& e) {  // an attachment or metadata record the summary points at is damaged
      err << "swarmctl info: " << e.what() << "\n";
      return 1;
    }
  }
  if (undecoded) {
    err << fmt::format("swarmctl info: {} messages did not decode (printed with \"sample\": null and their \"error\")\n", undecoded);
    return 1;
  }
  if (!reader->damage().empty()) {
    err << fmt::format("swarmctl info: {} damaged stretch(es) skipped; `swarmctl info --salvage {}` rewrites the file without them\n",
                       reader->damage().size(), o.path);
    return 1;
  }
  if (!reader->indexed())
    err << fmt::format("swarmctl info: warning: {} is not indexed ({}): `swarmctl info --salvage {}` adds the summary\n", o.path, reader->scan_reason(),
                       o.path);
  return 0;
}

}  // namespace swarm::cli
