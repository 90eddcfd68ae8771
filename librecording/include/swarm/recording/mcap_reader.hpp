#pragma once
// Reads an MCAP file. An indexed file (its Footer, summary and summary CRC intact) is read through
// its summary: the schemas, channels, statistics and chunk indexes come from there, and a query for
// some topics or a time range reads only the chunks that hold them. A file without a usable summary
// (a recorder killed mid-mission, a cut copy) is scanned once from the start instead: every complete
// chunk whose CRC checks is taken, a damaged one is skipped and named, and the cut tail is reported.
// Chunk CRCs are checked on every read. The file is mapped, not copied.

#include "swarm/recording/mcap_records.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::recording {

// A message as read() hands it out: `data` points into the decompressed chunk (or the mapped file)
// and is valid only during the callback; copy it to keep it.
struct Message {
  const mcap::Channel* channel = nullptr;
  const mcap::Schema* schema = nullptr;  // nullptr: the channel has none
  mcap::MessageHeader header;
  std::span<const std::uint8_t> data;
};

struct Query {
  std::vector<std::string> topics;  // empty: every topic
  std::uint64_t start = 0;          // log_time range, inclusive
  std::uint64_t end = std::numeric_limits<std::uint64_t>::max();
};

// A stretch of the file a scan could not use.
struct Damage {
  std::uint64_t offset = 0;
  std::string what;
};

class McapReader {
 public:
  // Throws mcap::FormatError (naming the file) when it is not an MCAP file at all. `scan`: ignore any
  // summary and scan the data section (what salvage does).
  explicit McapReader(const std::string& path, bool scan = false);
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] bool indexed() const { return indexed_; }
  // Why the file was scanned rather than read through its summary (empty when indexed).
  [[nodiscard]] const std::string& scan_reason() const { return scan_reason_; }
  [[nodiscard]] const mcap::Header& header() const { return header_; }
  [[nodiscard]] const std::map<std::uint16_t, mcap::Schema>& schemas() const { return schemas_; }
  [[nodiscard]] const std::map<std::uint16_t, mcap::Channel>& channels() const { return channels_; }
  [[nodiscard]] const mcap::Channel* channel(std::string_view topic) const;
  // From the summary, or counted by the scan.
  [[nodiscard]] const mcap::Statistics& statistics() const { return statistics_; }
  [[nodiscard]] const std::vector<mcap::ChunkIndex>& chunk_indexes() const { return chunks_; }
  [[nodiscard]] std::vector<mcap::Attachment> attachments() const;
  [[nodiscard]] std::vector<mcap::Metadata> metadata() const;
  // What a scan skipped: damaged chunks, a data section whose CRC does not match, unreadable bytes.
  [[nodiscard]] const std::vector<Damage>& damage() const { return damage_; }
  // The scan found the file cut inside a record at this offset (a recorder killed); nullopt if not.
  [[nodiscard]] const std::optional<std::uint64_t>& cut_at() const { return cut_at_; }
  [[nodiscard]] std::uint64_t file_bytes() const { return size_; }
  // The data section's CRC as the file states it, and whether the bytes match it (nullopt: the
  // file states none, or has no DataEnd).
  [[nodiscard]] std::optional<bool> data_section_crc_ok() const;

  // Calls `f` for every message the query selects, chunk by chunk in time order and by log time
  // within a chunk. Throws mcap::FormatError (naming the file and the chunk's offset) on a chunk
  // that does not decompress or whose CRC does not match; with `skipped`, such a chunk is noted
  // there and the reading goes on (salvage).
  void read(const Query& query, const std::function<void(const Message&)>& f, std::vector<Damage>* skipped = nullptr) const;

 private:
  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return {data_, size_}; }
  [[nodiscard]] std::string where(std::uint64_t offset) const;
  void open(bool scan_only);
  bool read_summary();  // false: no usable summary (scan_reason_ says why)
  void scan();
  void scan_chunk_records(std::string_view records, std::uint64_t chunk_offset, bool count);
  void add_schema(const mcap::Schema& s, std::uint64_t at);
  void add_channel(const mcap::Channel& c, std::uint64_t at);
  std::string chunk_records(const mcap::ChunkIndex& index) const;
  // The content of the `op` record at `offset` (where an index points); throws FormatError.
  mcap::Decoder record_at(std::uint64_t offset, mcap::Op op) const;

  std::string path_;
  int fd_ = -1;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  bool indexed_ = false;
  std::string scan_reason_;
  mcap::Header header_;
  std::map<std::uint16_t, mcap::Schema> schemas_;
  std::map<std::uint16_t, mcap::Channel> channels_;
  mcap::Statistics statistics_;
  std::vector<mcap::ChunkIndex> chunks_;
  std::vector<mcap::AttachmentIndex> attachment_indexes_;
  std::vector<mcap::MetadataIndex> metadata_indexes_;
  std::vector<std::uint64_t> loose_messages_;  // offsets of Message records outside chunks
  std::vector<Damage> damage_;
  std::optional<std::uint64_t> cut_at_;
  std::optional<std::uint64_t> data_end_at_;
  std::uint32_t data_section_crc_ = 0;
};

}  // namespace swarm::recording
