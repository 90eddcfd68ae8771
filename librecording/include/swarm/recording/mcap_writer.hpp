#pragma once
// Writes an indexed MCAP file (https://mcap.dev/spec): Header, the Schemas, Channels, Attachments and
// Metadata as they are added, Messages in Chunks (each followed by its MessageIndex records), then
// on close() DataEnd, the summary (Schemas, Channels, Statistics, ChunkIndexes, AttachmentIndexes,
// MetadataIndexes, SummaryOffsets), Footer and the closing magic, with every CRC filled in.
//
// A chunk goes to the kernel in one write(2) as soon as it is complete (chunk_bytes of records, or
// flush()), so a writer killed with -9 leaves every completed chunk in the file: stream readers take
// them, and salvage (salvage.hpp) adds the summary. A write that fails (a full disk) throws; the
// half-written record is truncated away and that chunk's messages are counted in lost(), so the
// file stays valid and later chunks still go in. Not thread-safe: the recorder serialises.

#include "swarm/recording/compression.hpp"
#include "swarm/recording/mcap_records.hpp"

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace swarm::recording {

struct WriterOptions {
  Compression compression = Compression::zstd;
  std::size_t chunk_bytes = 1u << 20;    // uncompressed records per chunk
  std::string profile;                   // "": no well-known profile (ros1/ros2 would promise ROS types)
  std::string library = "silentswarm";
};

class McapWriter {
 public:
  // Creates (or truncates) `path` and writes the magic and Header. Throws std::runtime_error naming
  // the file when it cannot.
  McapWriter(const std::string& path, WriterOptions options = {});
  ~McapWriter();  // close(), errors swallowed: call close() to see them
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids count from 1 (0 means "no schema" in a Channel). Written at once, before any message of theirs.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const mcap::StringMap& metadata);
  void add_attachment(const mcap::Attachment& attachment);
  void add_metadata(const mcap::Metadata& metadata);

  // Appends a message to the open chunk; writes the chunk once it holds chunk_bytes.
  void write(const mcap::MessageHeader& header, std::span<const std::uint8_t> data);
  // Writes the open chunk now (if it holds anything).
  void flush();
  // Writes the last chunk, DataEnd, the summary and the Footer. Idempotent.
  void close();

  // Messages written to the file, and in the open chunk.
  [[nodiscard]] std::uint64_t messages() const { return stats_.message_count + open_messages(); }
  // Messages of chunks a failed write(2) lost (a full disk): they are not in the file.
  [[nodiscard]] std::uint64_t lost() const { return lost_; }
  [[nodiscard]] std::uint64_t bytes_written() const { return offset_; }
  [[nodiscard]] std::uint32_t chunks() const { return stats_.chunk_count; }
  [[nodiscard]] bool chunk_open() const { return !records_.empty(); }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  void put(const std::string& bytes);  // one write(2), folded into the data section CRC
  void put_summary();
  [[nodiscard]] std::uint64_t open_messages() const;  // in the open chunk

  std::string path_;
  WriterOptions options_;
  int fd_ = -1;
  bool closed_ = false;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<mcap::Schema> schemas_;
  std::vector<mcap::Channel> channels_;
  std::vector<mcap::ChunkIndex> chunk_indexes_;
  std::vector<mcap::AttachmentIndex> attachment_indexes_;
  std::vector<mcap::MetadataIndex> metadata_indexes_;
  mcap::Statistics stats_;
  // The open chunk: its records, its time range, and per channel (log_time, offset) for its index.
  std::string records_;
  std::map<std::uint16_t, std::uint64_t> chunk_messages_;    // its messages by channel
  std::uint64_t lost_ = 0;
  bool broken_ = false;  // a failed write could not be taken back: the file is left as it is
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_entries_;  // by channel id
  std::string scratch_;
};

}  // namespace swarm::recording
