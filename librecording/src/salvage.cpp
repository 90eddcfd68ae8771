#include "swarm/recording/salvage.hpp"

#include "swarm/recording/mcap_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>

namespace swarm::recording {

SalvageReport salvage(const std::string& path, Compression compression) {
  SalvageReport report;
  // Through the summary where it is intact (it finds every chunk even past a damaged record
  // length), else by a scan; either way a chunk that does not check out is skipped and named.
  std::unique_ptr<McapReader> indexed = std::make_unique<McapReader>(path);
  report.was_indexed = indexed->indexed();
  if (!report.was_indexed) indexed.reset();
  const std::unique_ptr<McapReader> scanned = indexed ? nullptr : std::make_unique<McapReader>(path, /*scan=*/true);
  const McapReader& in = indexed ? *indexed : *scanned;
  report.bytes_before = in.file_bytes();
  report.cut_at = in.cut_at();
  report.damage = in.damage();
  const std::string tmp = path + ".salvage";
  try {
    WriterOptions options;
    options.compression = compression;
    options.profile = in.header().profile;
    options.library = in.header().library.empty() ? "silentswarm" : in.header().library;
    McapWriter out(tmp, options);
    std::map<std::uint16_t, std::uint16_t> schema_ids{{0, 0}}, channel_ids;
    for (const auto& [id, s] : in.schemas()) schema_ids[id] = out.add_schema(s.name, s.encoding, s.data);
    for (const auto& [id, c] : in.channels()) channel_ids[id] = out.add_channel(schema_ids[c.schema_id], c.topic, c.message_encoding, c.metadata);
    for (const auto& a : in.attachments()) out.add_attachment(a);
    for (const auto& m : in.metadata()) out.add_metadata(m);
    std::vector<Damage> skipped;
    in.read(
        Query{},
        [&](const Message& m) {
          mcap::MessageHeader h = m.header;
          h.channel_id = channel_ids.at(h.channel_id);
          out.write(h, m.data);
        },
        &skipped);
    report.damage.insert(report.damage.end(), skipped.begin(), skipped.end());
    report.chunks = static_cast<std::uint32_t>(in.chunk_indexes().size() - skipped.size());
    out.close();
    report.messages = out.messages();
    report.bytes_after = out.bytes_written();
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot replace {} with its salvaged copy: {}", path, why));
  }
  return report;
}

}  // namespace swarm::recording
