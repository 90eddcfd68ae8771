#pragma once
// The records of an MCAP file (https://mcap.dev/spec, version 0) and their byte encoding: every
// record is `opcode u8 | content length u64 | content`, little endian, strings and byte arrays with a
// u32 length, maps with a u32 byte length. The writer, the reader and salvage share these.

#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::recording::mcap {

inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum class Op : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};
const char* op_name(std::uint8_t op);

// opcode (1) + content length (8)
inline constexpr std::size_t kRecordPrefix = 9;
// The Footer record (prefix + 20 bytes of content) and the closing magic.
inline constexpr std::size_t kFooterRecord = kRecordPrefix + 20;

using StringMap = std::map<std::string, std::string>;

struct Header {
  std::string profile;
  std::string library;
};
struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};
struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  StringMap metadata;
};
struct MessageHeader {  // the Message record's fields before its data
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
};
inline constexpr std::size_t kMessageHeaderBytes = 2 + 4 + 8 + 8;
struct ChunkHeader {  // the Chunk record's fields; `records` follows
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
};
struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};
struct Attachment {
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::string name;
  std::string media_type;
  std::string data;
};
struct AttachmentIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::uint64_t data_size = 0;
  std::string name;
  std::string media_type;
};
struct Metadata {
  std::string name;
  StringMap metadata;
};
struct MetadataIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::string name;
};
struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};
struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};
struct Footer {
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};

// A record that does not decode: names what and where (the byte offset in the file, or in a
// chunk's records).
struct FormatError : std::runtime_error {
  FormatError(std::uint64_t at, const std::string& what);
  std::uint64_t offset;
};

// Appends encoded records to a byte string.
class Encoder {
 public:
  explicit Encoder(std::string& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void str(std::string_view s);     // u32 length + bytes
  void map(const StringMap& m);     // u32 byte length + pairs
  void map(const std::map<std::uint16_t, std::uint64_t>& m);
  // Starts a record; end() fills in its content length.
  void begin(Op op);
  void end();

  void header(const Header& h);
  void schema(const Schema& s);
  void channel(const Channel& c);
  void message(const MessageHeader& m, std::span<const std::uint8_t> data);
  void chunk(const ChunkHeader& c, std::string_view records);
  void message_index(std::uint16_t channel_id, const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries);
  void chunk_index(const ChunkIndex& c);
  void attachment(const Attachment& a);  // with its CRC
  void attachment_index(const AttachmentIndex& a);
  void metadata(const Metadata& m);
  void metadata_index(const MetadataIndex& m);
  void statistics(const Statistics& s);
  void summary_offset(const SummaryOffset& s);
  void data_end(std::uint32_t data_section_crc);
  void footer(const Footer& f);

 private:
  void le(std::uint64_t v, int bytes);
  std::string& out_;
  std::size_t start_ = 0;
};

// Reads the fields of one record's content; throws FormatError naming `base` + the offset.
class Decoder {
 public:
  Decoder(std::span<const std::uint8_t> content, std::uint64_t base) : in_(content), base_(base) {}
  std::uint8_t u8();
  std::uint16_t u16();
  std::uint32_t u32();
  std::uint64_t u64();
  std::string str();
  std::span<const std::uint8_t> bytes32();
  std::span<const std::uint8_t> bytes64();
  StringMap map();
  std::map<std::uint16_t, std::uint64_t> map16();
  std::span<const std::uint8_t> rest() { return in_.subspan(pos_); }
  [[nodiscard]] std::size_t position() const { return pos_; }

  Header header();
  Schema schema();
  Channel channel();
  MessageHeader message_header();
  ChunkHeader chunk_header();  // leaves the records next: bytes64()
  ChunkIndex chunk_index();
  Attachment attachment();     // checks its CRC
  AttachmentIndex attachment_index();
  Metadata metadata();
  MetadataIndex metadata_index();
  Statistics statistics();
  SummaryOffset summary_offset();
  Footer footer();

 private:
  std::span<const std::uint8_t> take(std::size_t n);
  std::span<const std::uint8_t> in_;
  std::uint64_t base_;
  std::size_t pos_ = 0;
};

// One record in a byte range: its opcode and content, or why there is none.
struct RecordView {
  std::uint8_t op = 0;
  std::uint64_t offset = 0;  // of the opcode, from the range's base
  std::span<const std::uint8_t> content;
  [[nodiscard]] std::uint64_t end() const { return offset + kRecordPrefix + content.size(); }
};
enum class NextRecord { ok, end, truncated };
// The record at `pos` of `bytes` (whose first byte is at `base` in the file).
NextRecord next_record(std::span<const std::uint8_t> bytes, std::size_t pos, std::uint64_t base, RecordView& record);

// CRC-32 (IEEE, as zlib): `crc` continues an earlier value (0 to start).
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = 0);
inline std::uint32_t crc32(std::string_view bytes, std::uint32_t crc = 0) {
  return crc32(std::span(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), crc);
}

}  // namespace swarm::recording::mcap
