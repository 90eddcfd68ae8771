#include "swarm/recording/mcap_reader.hpp"

#include "swarm/recording/compression.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace swarm::recording {

using namespace mcap;

namespace {

std::string_view as_chars(std::span<const std::uint8_t> b) { return {reinterpret_cast<const char*>(b.data()), b.size()}; }
std::span<const std::uint8_t> as_bytes(std::string_view s) { return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}; }

}  // namespace

McapReader::McapReader(const std::string& path, bool scan_only) : path_(path) {
  // The destructor does not run for a constructor that throws: the mapping and the descriptor go here.
  try {
    open(scan_only);
  } catch (...) {
    if (data_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
    if (fd_ >= 0) ::close(fd_);
    data_ = nullptr;
    fd_ = -1;
    throw;
  }
}

void McapReader::open(bool scan_only) {
  const std::string& path = path_;
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw FormatError(0, fmt::format("cannot open {}: {}", path, std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw FormatError(0, fmt::format("cannot stat {}: {}", path, std::strerror(errno)));
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ > 0) {
    void* m = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
    if (m == MAP_FAILED) throw FormatError(0, fmt::format("cannot map {}: {}", path, std::strerror(errno)));
    data_ = static_cast<const std::uint8_t*>(m);
  }
  if (size_ < kMagic.size() || as_chars(bytes().first(kMagic.size())) != kMagic) {
    const bool old = size_ >= 3 && as_chars(bytes().first(std::min<std::size_t>(size_, 32))).find("silentswarm-recording") != std::string_view::npos;
    if (old)
      throw FormatError(0, fmt::format("{} is a .swarmrec recording (SilentSwarm's own format before MCAP); this swarmctl reads MCAP only "
                                       "(docs/recordings.md: re-record the mission)",
                                       path));
    throw FormatError(0, fmt::format("{} is not an MCAP file (no MCAP magic at its start)", path));
  }
  if (scan_only) scan_reason_ = "scan asked for";
  {
    RecordView r;
    if (next_record(bytes(), kMagic.size(), 0, r) == NextRecord::ok && r.op == static_cast<std::uint8_t>(Op::header))
      header_ = Decoder(r.content, kMagic.size() + kRecordPrefix).header();
  }
  if (!scan_only && read_summary()) {
    indexed_ = true;
  } else {
    schemas_.clear();
    channels_.clear();
    chunks_.clear();
    attachment_indexes_.clear();
    metadata_indexes_.clear();
    statistics_ = {};
    scan();
  }
}

McapReader::~McapReader() {
  if (data_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
  if (fd_ >= 0) ::close(fd_);
}

std::string McapReader::where(std::uint64_t offset) const { return fmt::format("{} at byte {}", path_, offset); }

const Channel* McapReader::channel(std::string_view topic) const {
  for (const auto& [id, c] : channels_)
    if (c.topic == topic) return &c;
  return nullptr;
}

void McapReader::add_schema(const Schema& s, std::uint64_t at) {
  if (s.id == 0) throw FormatError(at, fmt::format("{}: schema id 0", where(at)));
  const auto [it, fresh] = schemas_.emplace(s.id, s);
  if (!fresh && (it->second.name != s.name || it->second.data != s.data || it->second.encoding != s.encoding))
    throw FormatError(at, fmt::format("{}: schema {} defined twice, differently", where(at), s.id));
}

void McapReader::add_channel(const Channel& c, std::uint64_t at) {
  if (c.schema_id != 0 && !schemas_.count(c.schema_id))
    throw FormatError(at, fmt::format("{}: channel {} ({}) names schema {}, which is not defined", where(at), c.id, c.topic, c.schema_id));
  const auto [it, fresh] = channels_.emplace(c.id, c);
  if (!fresh && (it->second.topic != c.topic || it->second.schema_id != c.schema_id))
    throw FormatError(at, fmt::format("{}: channel {} defined twice, differently", where(at), c.id));
}

bool McapReader::read_summary() {
  const std::size_t tail = kFooterRecord + kMagic.size();
  if (size_ < kMagic.size() + tail || as_chars(bytes().last(kMagic.size())) != kMagic) {
    scan_reason_ = "no footer (the file was cut short, or its recorder did not close it)";
    return false;
  }
  const std::uint64_t footer_at = size_ - tail;
  RecordView r;
  if (next_record(bytes(), footer_at, 0, r) != NextRecord::ok || r.op != static_cast<std::uint8_t>(Op::footer) ||
      r.content.size() != 20) {
    scan_reason_ = "no footer record before the closing magic";
    return false;
  }
  const Footer footer = Decoder(r.content, footer_at + kRecordPrefix).footer();
  if (footer.summary_start == 0) {
    scan_reason_ = "no summary";
    return false;
  }
  if (footer.summary_start >= footer_at || footer.summary_start < kMagic.size() ||
      (footer.summary_offset_start != 0 && (footer.summary_offset_start < footer.summary_start || footer.summary_offset_start > footer_at))) {
    scan_reason_ = fmt::format("the footer's summary offsets ({}, {}) are outside the file", footer.summary_start, footer.summary_offset_start);
    return false;
  }
  if (footer.summary_crc != 0 &&
      footer.summary_crc != crc32(bytes().subspan(footer.summary_start, footer_at + kFooterRecord - 4 - footer.summary_start))) {
    scan_reason_ = "the summary's CRC does not match (the summary is damaged)";
    return false;
  }
  const std::uint64_t summary_end = footer.summary_offset_start ? footer.summary_offset_start : footer_at;
  try {
    for (std::uint64_t pos = footer.summary_start; pos < summary_end;) {
      if (next_record(bytes().first(summary_end), pos, 0, r) != NextRecord::ok) throw FormatError(pos, "a summary record runs past the summary");
      Decoder d(r.content, pos + kRecordPrefix);
      switch (static_cast<Op>(r.op)) {
        case Op::schema: add_schema(d.schema(), pos); break;
        case Op::channel: add_channel(d.channel(), pos); break;
        case Op::statistics: statistics_ = d.statistics(); break;
        case Op::chunk_index: chunks_.push_back(d.chunk_index()); break;
        case Op::attachment_index: attachment_indexes_.push_back(d.attachment_index()); break;
        case Op::metadata_index: metadata_indexes_.push_back(d.metadata_index()); break;
        default: break;  // other summary records are for other readers
      }
      pos = r.end();
    }
  } catch (const FormatError& e) {
    scan_reason_ = fmt::format("the summary does not decode ({})", e.what());
    return false;
  }
  for (const auto& c : chunks_)
    if (c.chunk_start_offset > footer.summary_start || c.chunk_length > footer.summary_start - c.chunk_start_offset) {
      scan_reason_ = fmt::format("a chunk index points past the data section (byte {})", c.chunk_start_offset);
      return false;
    }
  // The DataEnd record sits right before the summary.
  if (footer.summary_start >= kRecordPrefix + 4 && next_record(bytes(), footer.summary_start - kRecordPrefix - 4, 0, r) == NextRecord::ok &&
      r.op == static_cast<std::uint8_t>(Op::data_end) && r.content.size() == 4) {
    data_end_at_ = r.offset;
    data_section_crc_ = Decoder(r.content, r.offset + kRecordPrefix).u32();
  }
  std::sort(chunks_.begin(), chunks_.end(), [](const ChunkIndex& a, const ChunkIndex& b) {
    return a.message_start_time != b.message_start_time ? a.message_start_time < b.message_start_time : a.chunk_start_offset < b.chunk_start_offset;
  });
  return true;
}

void McapReader::scan_chunk_records(std::string_view records, std::uint64_t chunk_offset, bool count) {
  const auto in = as_bytes(records);
  RecordView r;
  for (std::size_t pos = 0;;) {
    const NextRecord n = next_record(in, pos, 0, r);
    if (n == NextRecord::end) break;
    if (n == NextRecord::truncated) throw FormatError(chunk_offset, fmt::format("{}: a record inside the chunk runs past its end", where(chunk_offset)));
    Decoder d(r.content, r.offset);
    if (r.op == static_cast<std::uint8_t>(Op::schema)) add_schema(d.schema(), chunk_offset);
    else if (r.op == static_cast<std::uint8_t>(Op::channel)) add_channel(d.channel(), chunk_offset);
    else if (r.op == static_cast<std::uint8_t>(Op::message) && count) {
      const MessageHeader h = d.message_header();
      if (!channels_.count(h.channel_id))
        throw FormatError(chunk_offset, fmt::format("{}: a message of channel {}, which is not defined before it", where(chunk_offset), h.channel_id));
      if (statistics_.message_count == 0) statistics_.message_start_time = statistics_.message_end_time = h.log_time;
      statistics_.message_start_time = std::min(statistics_.message_start_time, h.log_time);
      statistics_.message_end_time = std::max(statistics_.message_end_time, h.log_time);
      ++statistics_.message_count;
      ++statistics_.channel_message_counts[h.channel_id];
    }
    pos = static_cast<std::size_t>(r.end());
  }
}

void McapReader::scan() {
  RecordView r;
  std::uint64_t pos = kMagic.size();
  bool first = true;
  for (;;) {
    const NextRecord n = next_record(bytes(), pos, 0, r);
    if (n == NextRecord::end) {
      cut_at_ = pos;  // no DataEnd, no footer: cut between two records
      break;
    }
    if (n == NextRecord::truncated) {
      cut_at_ = pos;
      // A file that still ends with its footer and magic was not cut: a record's length is damaged,
      // and what follows it cannot be told apart from garbage.
      if (size_ >= kMagic.size() * 2 && as_chars(bytes().last(kMagic.size())) == kMagic)
        damage_.push_back(Damage{pos, fmt::format("a record whose length runs past the end of the file: the {} bytes from here are unreadable", size_ - pos)});
      break;
    }
    Decoder d(r.content, pos + kRecordPrefix);
    const auto op = static_cast<Op>(r.op);
    if (first && op != Op::header) throw FormatError(pos, fmt::format("{}: the first record is {}, not a Header", where(pos), op_name(r.op)));
    try {
      switch (op) {
        case Op::header:
          if (!first) throw FormatError(pos, "a second Header");
          header_ = d.header();
          break;
        case Op::schema: add_schema(d.schema(), pos); break;
        case Op::channel: add_channel(d.channel(), pos); break;
        case Op::message: {
          const MessageHeader h = d.message_header();
          if (!channels_.count(h.channel_id)) throw FormatError(pos, fmt::format("a message of channel {}, not defined before it", h.channel_id));
          loose_messages_.push_back(pos);
          if (statistics_.message_count == 0) statistics_.message_start_time = statistics_.message_end_time = h.log_time;
          statistics_.message_start_time = std::min(statistics_.message_start_time, h.log_time);
          statistics_.message_end_time = std::max(statistics_.message_end_time, h.log_time);
          ++statistics_.message_count;
          ++statistics_.channel_message_counts[h.channel_id];
          break;
        }
        case Op::chunk: {
          ChunkIndex index;
          const ChunkHeader h = d.chunk_header();
          const auto compressed = d.bytes64();
          index.message_start_time = h.message_start_time;
          index.message_end_time = h.message_end_time;
          index.chunk_start_offset = pos;
          index.chunk_length = r.end() - pos;
          index.compression = h.compression;
          index.compressed_size = compressed.size();
          index.uncompressed_size = h.uncompressed_size;
          try {
            const std::string records = chunk_records(index);
            const Statistics before = statistics_;
            try {
              scan_chunk_records(records, pos, true);
            } catch (...) {
              statistics_ = before;
              throw;
            }
            chunks_.push_back(std::move(index));
          } catch (const std::exception& e) {
            damage_.push_back(Damage{pos, fmt::format("chunk skipped: {}", e.what())});
          }
          break;
        }
        case Op::attachment: {
          const Attachment a = d.attachment();
          attachment_indexes_.push_back(AttachmentIndex{pos, r.end() - pos, a.log_time, a.create_time, a.data.size(), a.name, a.media_type});
          break;
        }
        case Op::metadata: metadata_indexes_.push_back(MetadataIndex{pos, r.end() - pos, d.metadata().name}); break;
        case Op::data_end:
          data_end_at_ = pos;
          data_section_crc_ = d.u32();
          break;
        default: break;  // indexes and summary records: rebuilt from the data; unknown opcodes are skipped (spec)
      }
    } catch (const FormatError& e) {
      damage_.push_back(Damage{pos, fmt::format("{} record skipped: {}", op_name(r.op), e.what())});
    }
    first = false;
    if (op == Op::data_end) break;
    pos = r.end();
  }
  statistics_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  statistics_.channel_count = static_cast<std::uint32_t>(channels_.size());
  statistics_.chunk_count = static_cast<std::uint32_t>(chunks_.size());
  statistics_.attachment_count = static_cast<std::uint32_t>(attachment_indexes_.size());
  statistics_.metadata_count = static_cast<std::uint32_t>(metadata_indexes_.size());
  if (const auto ok = data_section_crc_ok(); ok && !*ok) damage_.push_back(Damage{*data_end_at_, "the data section's CRC does not match"});
}

std::optional<bool> McapReader::data_section_crc_ok() const {
  if (!data_end_at_ || data_section_crc_ == 0) return std::nullopt;
  return crc32(bytes().first(*data_end_at_)) == data_section_crc_;
}

std::string McapReader::chunk_records(const ChunkIndex& index) const {
  const std::uint64_t at = index.chunk_start_offset;
  Decoder d = record_at(at, Op::chunk);
  const ChunkHeader h = d.chunk_header();
  const auto compressed = d.bytes64();
  const auto compression = compression_from_name(h.compression);
  if (!compression) throw FormatError(at, fmt::format("{}: chunk compressed with '{}', which this build does not read", where(at), h.compression));
  std::string records;
  try {
    records = decompress(*compression, compressed, h.uncompressed_size);
  } catch (const std::exception& e) {
    throw FormatError(at, fmt::format("{}: chunk does not decompress ({})", where(at), e.what()));
  }
  if (h.uncompressed_crc != 0 && crc32(records) != h.uncompressed_crc) throw FormatError(at, fmt::format("{}: chunk CRC mismatch (the file is damaged)", where(at)));
  return records;
}

Decoder McapReader::record_at(std::uint64_t offset, Op op) const {
  RecordView r;
  if (offset > size_ || next_record(bytes(), offset, 0, r) != NextRecord::ok || r.op != static_cast<std::uint8_t>(op))
    throw FormatError(offset, fmt::format("{}: no {} record where the index says", where(offset), op_name(static_cast<std::uint8_t>(op))));
  return Decoder(r.content, offset + kRecordPrefix);
}

std::vector<Attachment> McapReader::attachments() const {
  std::vector<Attachment> out;
  for (const auto& i : attachment_indexes_) out.push_back(record_at(i.offset, Op::attachment).attachment());
  return out;
}

std::vector<Metadata> McapReader::metadata() const {
  std::vector<Metadata> out;
  for (const auto& i : metadata_indexes_) out.push_back(record_at(i.offset, Op::metadata).metadata());
  return out;
}

void McapReader::read(const Query& q, const std::function<void(const Message&)>& f, std::vector<Damage>* skipped) const {
  std::vector<std::uint16_t> wanted;
  for (const auto& [id, c] : channels_)
    if (q.topics.empty() || std::find(q.topics.begin(), q.topics.end(), c.topic) != q.topics.end()) wanted.push_back(id);
  if (wanted.empty()) return;
  auto selected = [&](std::uint16_t id) { return std::binary_search(wanted.begin(), wanted.end(), id); };
  auto message = [&](const RecordView& r, std::uint64_t at) {
    Decoder d(r.content, at);
    Message m;
    m.header = d.message_header();
    if (!selected(m.header.channel_id) || m.header.log_time < q.start || m.header.log_time > q.end) return std::optional<Message>{};
    const auto c = channels_.find(m.header.channel_id);
    m.channel = &c->second;
    const auto s = schemas_.find(c->second.schema_id);
    m.schema = s == schemas_.end() ? nullptr : &s->second;
    m.data = d.rest();
    return std::optional<Message>{m};
  };
  std::vector<Message> batch;
  for (const auto& index : chunks_) {
    if (index.message_end_time < q.start || index.message_start_time > q.end) continue;
    if (!index.message_index_offsets.empty() &&
        std::none_of(index.message_index_offsets.begin(), index.message_index_offsets.end(), [&](const auto& e) { return selected(e.first); }))
      continue;  // the chunk holds none of the wanted topics
    std::string records;
    try {
      records = chunk_records(index);
    } catch (const FormatError& e) {
      if (!skipped) throw;
      skipped->push_back(Damage{index.chunk_start_offset, fmt::format("chunk skipped: {}", e.what())});
      continue;
    }
    const auto in = as_bytes(records);
    batch.clear();
    RecordView r;
    for (std::size_t pos = 0; next_record(in, pos, 0, r) == NextRecord::ok; pos = static_cast<std::size_t>(r.end()))
      if (r.op == static_cast<std::uint8_t>(Op::message))
        if (auto m = message(r, index.chunk_start_offset)) batch.push_back(*m);
    std::stable_sort(batch.begin(), batch.end(), [](const Message& a, const Message& b) { return a.header.log_time < b.header.log_time; });
    for (const Message& m : batch) f(m);
  }
  for (const std::uint64_t at : loose_messages_) {
    RecordView r;
    if (next_record(bytes(), at, 0, r) == NextRecord::ok)
      if (auto m = message(r, at)) f(*m);
  }
}

}  // namespace swarm::recording
