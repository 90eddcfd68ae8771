#pragma once
// Salvage: rewrites an MCAP file that lost its summary (a recorder killed with -9, a cut copy) or
// holds damaged chunks as a whole, indexed file: its schemas, channels, attachments, metadata and the
// messages of every complete chunk whose CRC checks, re-chunked, with a new summary. A file whose
// summary is intact is read through it (so a damaged record length does not hide the chunks after
// it), any other is scanned. The old file is replaced only once the new one is complete (write to a
// temporary, then rename).

#include "swarm/recording/compression.hpp"
#include "swarm/recording/mcap_reader.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace swarm::recording {

struct SalvageReport {
  std::uint64_t messages = 0;         // kept
  std::uint32_t chunks = 0;           // chunks read (complete, their CRC checked)
  std::uint64_t bytes_before = 0;
  std::uint64_t bytes_after = 0;
  std::optional<std::uint64_t> cut_at;  // where the old file was cut (its tail from here is gone)
  std::vector<Damage> damage;         // what was skipped
  bool was_indexed = false;           // it had a usable summary already
};

// Throws mcap::FormatError when `path` is not an MCAP file, std::runtime_error when the new file
// cannot be written (the old one is then left as it was).
SalvageReport salvage(const std::string& path, Compression compression = Compression::zstd);

}  // namespace swarm::recording
