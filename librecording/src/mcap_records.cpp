#include "swarm/recording/mcap_records.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <cstring>

namespace swarm::recording::mcap {

const char* op_name(std::uint8_t op) {
  switch (static_cast<Op>(op)) {
    case Op::header: return "Header";
    case Op::footer: return "Footer";
    case Op::schema: return "Schema";
    case Op::channel: return "Channel";
    case Op::message: return "Message";
    case Op::chunk: return "Chunk";
    case Op::message_index: return "MessageIndex";
    case Op::chunk_index: return "ChunkIndex";
    case Op::attachment: return "Attachment";
    case Op::attachment_index: return "AttachmentIndex";
    case Op::statistics: return "Statistics";
    case Op::metadata: return "Metadata";
    case Op::metadata_index: return "MetadataIndex";
    case Op::summary_offset: return "SummaryOffset";
    case Op::data_end: return "DataEnd";
  }
  return "unknown";
}

FormatError::FormatError(std::uint64_t at, const std::string& what) : std::runtime_error(fmt::format("at byte {}: {}", at, what)), offset(at) {}

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  // zlib takes a uInt length: feed large ranges in pieces.
  uLong c = crc;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - pos, 1u << 30);
    c = ::crc32(c, bytes.data() + pos, static_cast<uInt>(n));
    pos += n;
  }
  return static_cast<std::uint32_t>(c);
}

// ---- Encoder ----

void Encoder::le(std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

void Encoder::str(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size()));
  out_.append(s);
}

void Encoder::map(const StringMap& m) {
  std::uint64_t n = 0;
  for (const auto& [k, v] : m) n += 8 + k.size() + v.size();
  u32(static_cast<std::uint32_t>(n));
  for (const auto& [k, v] : m) {
    str(k);
    str(v);
  }
}

void Encoder::map(const std::map<std::uint16_t, std::uint64_t>& m) {
  u32(static_cast<std::uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    u16(k);
    u64(v);
  }
}

void Encoder::begin(Op op) {
  u8(static_cast<std::uint8_t>(op));
  start_ = out_.size();
  u64(0);
}

void Encoder::end() {
  const std::uint64_t n = out_.size() - start_ - 8;
  for (int i = 0; i < 8; ++i) out_[start_ + i] = static_cast<char>((n >> (8 * i)) & 0xFF);
}

void Encoder::header(const Header& h) {
  begin(Op::header);
  str(h.profile);
  str(h.library);
  end();
}

void Encoder::schema(const Schema& s) {
  begin(Op::schema);
  u16(s.id);
  str(s.name);
  str(s.encoding);
  str(s.data);
  end();
}

void Encoder::channel(const Channel& c) {
  begin(Op::channel);
  u16(c.id);
  u16(c.schema_id);
  str(c.topic);
  str(c.message_encoding);
  map(c.metadata);
  end();
}

void Encoder::message(const MessageHeader& m, std::span<const std::uint8_t> data) {
  begin(Op::message);
  u16(m.channel_id);
  u32(m.sequence);
  u64(m.log_time);
  u64(m.publish_time);
  out_.append(reinterpret_cast<const char*>(data.data()), data.size());
  end();
}

void Encoder::chunk(const ChunkHeader& c, std::string_view records) {
  begin(Op::chunk);
  u64(c.message_start_time);
  u64(c.message_end_time);
  u64(c.uncompressed_size);
  u32(c.uncompressed_crc);
  str(c.compression);
  u64(records.size());
  out_.append(records);
  end();
}

void Encoder::message_index(std::uint16_t channel_id, const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries) {
  begin(Op::message_index);
  u16(channel_id);
  u32(static_cast<std::uint32_t>(entries.size() * 16));
  for (const auto& [t, off] : entries) {
    u64(t);
    u64(off);
  }
  end();
}

void Encoder::chunk_index(const ChunkIndex& c) {
  begin(Op::chunk_index);
  u64(c.message_start_time);
  u64(c.message_end_time);
  u64(c.chunk_start_offset);
  u64(c.chunk_length);
  map(c.message_index_offsets);
  u64(c.message_index_length);
  str(c.compression);
  u64(c.compressed_size);
  u64(c.uncompressed_size);
  end();
}

void Encoder::attachment(const Attachment& a) {
  begin(Op::attachment);
  const std::size_t content = out_.size();
  u64(a.log_time);
  u64(a.create_time);
  str(a.name);
  str(a.media_type);
  u64(a.data.size());
  out_.append(a.data);
  u32(crc32(std::string_view(out_).substr(content)));  // the content before the crc field
  end();
}

void Encoder::attachment_index(const AttachmentIndex& a) {
  begin(Op::attachment_index);
  u64(a.offset);
  u64(a.length);
  u64(a.log_time);
  u64(a.create_time);
  u64(a.data_size);
  str(a.name);
  str(a.media_type);
  end();
}

void Encoder::metadata(const Metadata& m) {
  begin(Op::metadata);
  str(m.name);
  map(m.metadata);
  end();
}

void Encoder::metadata_index(const MetadataIndex& m) {
  begin(Op::metadata_index);
  u64(m.offset);
  u64(m.length);
  str(m.name);
  end();
}

void Encoder::statistics(const Statistics& s) {
  begin(Op::statistics);
  u64(s.message_count);
  u16(s.schema_count);
  u32(s.channel_count);
  u32(s.attachment_count);
  u32(s.metadata_count);
  u32(s.chunk_count);
  u64(s.message_start_time);
  u64(s.message_end_time);
  map(s.channel_message_counts);
  end();
}

void Encoder::summary_offset(const SummaryOffset& s) {
  begin(Op::summary_offset);
  u8(s.group_opcode);
  u64(s.group_start);
  u64(s.group_length);
  end();
}

void Encoder::data_end(std::uint32_t data_section_crc) {
  begin(Op::data_end);
  u32(data_section_crc);
  end();
}

void Encoder::footer(const Footer& f) {
  begin(Op::footer);
  u64(f.summary_start);
  u64(f.summary_offset_start);
  u32(f.summary_crc);
  end();
}

// ---- Decoder ----

std::span<const std::uint8_t> Decoder::take(std::size_t n) {
  if (n > in_.size() - pos_)
    throw FormatError(base_ + pos_, fmt::format("a field of {} bytes runs past the end of its record ({} bytes left)", n, in_.size() - pos_));
  auto s = in_.subspan(pos_, n);
  pos_ += n;
  return s;
}

std::uint8_t Decoder::u8() { return take(1)[0]; }
std::uint16_t Decoder::u16() {
  auto b = take(2);
  return static_cast<std::uint16_t>(b[0] | (b[1] << 8));
}
std::uint32_t Decoder::u32() {
  auto b = take(4);
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | b[static_cast<std::size_t>(i)];
  return v;
}
std::uint64_t Decoder::u64() {
  auto b = take(8);
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | b[static_cast<std::size_t>(i)];
  return v;
}
std::string Decoder::str() {
  auto b = bytes32();
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}
std::span<const std::uint8_t> Decoder::bytes32() { return take(u32()); }
std::span<const std::uint8_t> Decoder::bytes64() {
  const std::uint64_t n = u64();
  if (n > in_.size() - pos_) throw FormatError(base_ + pos_, fmt::format("a byte array of {} bytes runs past the end of its record", n));
  return take(static_cast<std::size_t>(n));
}

StringMap Decoder::map() {
  const std::uint64_t at = base_ + pos_ + 4;
  Decoder m(bytes32(), at);
  StringMap out;
  while (m.position() < m.in_.size()) {
    std::string k = m.str();
    out[k] = m.str();
  }
  return out;
}

std::map<std::uint16_t, std::uint64_t> Decoder::map16() {
  const std::uint64_t at = base_ + pos_ + 4;
  Decoder m(bytes32(), at);
  std::map<std::uint16_t, std::uint64_t> out;
  while (m.position() < m.in_.size()) {
    const std::uint16_t k = m.u16();
    out[k] = m.u64();
  }
  return out;
}

Header Decoder::header() {
  Header h;
  h.profile = str();
  h.library = str();
  return h;
}

Schema Decoder::schema() {
  Schema s;
  s.id = u16();
  s.name = str();
  s.encoding = str();
  s.data = str();
  return s;
}

Channel Decoder::channel() {
  Channel c;
  c.id = u16();
  c.schema_id = u16();
  c.topic = str();
  c.message_encoding = str();
  c.metadata = map();
  return c;
}

MessageHeader Decoder::message_header() {
  MessageHeader m;
  m.channel_id = u16();
  m.sequence = u32();
  m.log_time = u64();
  m.publish_time = u64();
  return m;
}

ChunkHeader Decoder::chunk_header() {
  ChunkHeader c;
  c.message_start_time = u64();
  c.message_end_time = u64();
  c.uncompressed_size = u64();
  c.uncompressed_crc = u32();
  c.compression = str();
  return c;
}

ChunkIndex Decoder::chunk_index() {
  ChunkIndex c;
  c.message_start_time = u64();
  c.message_end_time = u64();
  c.chunk_start_offset = u64();
  c.chunk_length = u64();
  c.message_index_offsets = map16();
  c.message_index_length = u64();
  c.compression = str();
  c.compressed_size = u64();
  c.uncompressed_size = u64();
  return c;
}

Attachment Decoder::attachment() {
  const std::uint64_t at = base_;
  Attachment a;
  a.log_time = u64();
  a.create_time = u64();
  a.name = str();
  a.media_type = str();
  auto data = bytes64();
  a.data.assign(reinterpret_cast<const char*>(data.data()), data.size());
  const std::size_t covered = pos_;
  const std::uint32_t crc = u32();
  if (crc != 0 && crc != crc32(in_.first(covered)))
    throw FormatError(at, fmt::format("attachment '{}': CRC mismatch (the file is damaged)", a.name));
  return a;
}

AttachmentIndex Decoder::attachment_index() {
  AttachmentIndex a;
  a.offset = u64();
  a.length = u64();
  a.log_time = u64();
  a.create_time = u64();
  a.data_size = u64();
  a.name = str();
  a.media_type = str();
  return a;
}

Metadata Decoder::metadata() {
  Metadata m;
  m.name = str();
  m.metadata = map();
  return m;
}

MetadataIndex Decoder::metadata_index() {
  MetadataIndex m;
  m.offset = u64();
  m.length = u64();
  m.name = str();
  return m;
}

Statistics Decoder::statistics() {
  Statistics s;
  s.message_count = u64();
  s.schema_count = u16();
  s.channel_count = u32();
  s.attachment_count = u32();
  s.metadata_count = u32();
  s.chunk_count = u32();
  s.message_start_time = u64();
  s.message_end_time = u64();
  s.channel_message_counts = map16();
  return s;
}

SummaryOffset Decoder::summary_offset() {
  SummaryOffset s;
  s.group_opcode = u8();
  s.group_start = u64();
  s.group_length = u64();
  return s;
}

Footer Decoder::footer() {
  Footer f;
  f.summary_start = u64();
  f.summary_offset_start = u64();
  f.summary_crc = u32();
  return f;
}

NextRecord next_record(std::span<const std::uint8_t> bytes, std::size_t pos, std::uint64_t base, RecordView& record) {
  if (pos >= bytes.size()) return NextRecord::end;
  if (bytes.size() - pos < kRecordPrefix) return NextRecord::truncated;
  std::uint64_t n = 0;
  for (int i = 8; i >= 1; --i) n = (n << 8) | bytes[pos + static_cast<std::size_t>(i)];
  if (n > bytes.size() - pos - kRecordPrefix) return NextRecord::truncated;
  record.op = bytes[pos];
  record.offset = base + pos;
  record.content = bytes.subspan(pos + kRecordPrefix, static_cast<std::size_t>(n));
  return NextRecord::ok;
}

}  // namespace swarm::recording::mcap
