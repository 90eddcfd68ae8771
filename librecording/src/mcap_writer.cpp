#include "swarm/recording/mcap_writer.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace swarm::recording {

using namespace mcap;

McapWriter::McapWriter(const std::string& path, WriterOptions options) : path_(path), options_(std::move(options)) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(fmt::format("cannot create {}: {}", path, std::strerror(errno)));
  std::string head(kMagic);
  Encoder(head).header(Header{options_.profile, options_.library});
  try {
    put(head);
  } catch (...) {
    ::close(fd_);  // the destructor does not run for a constructor that throws
    throw;
  }
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
  }
  if (fd_ >= 0) ::close(fd_);
}

void McapWriter::put(const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      // A record half written (a full disk) is taken back: the file stays a whole record sequence
      // and every offset the indexes hold stays true.
      if (::ftruncate(fd_, static_cast<off_t>(offset_)) != 0 || ::lseek(fd_, static_cast<off_t>(offset_), SEEK_SET) < 0) broken_ = true;
      throw std::runtime_error(fmt::format("cannot write {}: {}", path_, why));
    }
    done += static_cast<std::size_t>(n);
  }
  data_crc_ = crc32(bytes, data_crc_);
  offset_ += bytes.size();
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  scratch_.clear();
  Encoder(scratch_).schema(s);
  put(scratch_);
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                      const StringMap& metadata) {
  if (schema_id > schemas_.size()) throw std::invalid_argument(fmt::format("channel {}: no schema {}", topic, schema_id));
  Channel c{static_cast<std::uint16_t>(channels_.size() + 1), schema_id, topic, message_encoding, metadata};
  scratch_.clear();
  Encoder(scratch_).channel(c);
  put(scratch_);
  channels_.push_back(std::move(c));
  chunk_index_entries_.resize(channels_.size() + 1);
  return channels_.back().id;
}

void McapWriter::add_attachment(const Attachment& a) {
  scratch_.clear();
  Encoder(scratch_).attachment(a);
  attachment_indexes_.push_back(AttachmentIndex{offset_, scratch_.size(), a.log_time, a.create_time, a.data.size(), a.name, a.media_type});
  put(scratch_);
  ++stats_.attachment_count;
}

void McapWriter::add_metadata(const Metadata& m) {
  scratch_.clear();
  Encoder(scratch_).metadata(m);
  metadata_indexes_.push_back(MetadataIndex{offset_, scratch_.size(), m.name});
  put(scratch_);
  ++stats_.metadata_count;
}

void McapWriter::write(const MessageHeader& h, std::span<const std::uint8_t> data) {
  if (closed_) throw std::logic_error(fmt::format("{}: write after close", path_));
  if (h.channel_id == 0 || h.channel_id > channels_.size()) throw std::invalid_argument(fmt::format("{}: no channel {}", path_, h.channel_id));
  if (broken_) throw std::runtime_error(fmt::format("{}: a failed write could not be taken back; nothing more is written", path_));
  if (records_.empty()) chunk_start_ = chunk_end_ = h.log_time;
  chunk_start_ = std::min(chunk_start_, h.log_time);
  chunk_end_ = std::max(chunk_end_, h.log_time);
  chunk_index_entries_[h.channel_id].emplace_back(h.log_time, records_.size());
  Encoder(records_).message(h, data);
  ++chunk_messages_[h.channel_id];
  if (records_.size() >= options_.chunk_bytes) flush();
}

void McapWriter::flush() {
  if (records_.empty()) return;
  // A chunk that does not shrink is stored as it is (compression ""): "on if it pays", per chunk.
  Compression compression = options_.compression;
  std::string compressed = compress(compression, records_);
  if (compression != Compression::none && compressed.size() >= records_.size()) {
    compression = Compression::none;
    compressed = records_;
  }
  ChunkIndex index;
  index.message_start_time = chunk_start_;
  index.message_end_time = chunk_end_;
  index.chunk_start_offset = offset_;
  index.compression = std::string(compression_name(compression));
  index.compressed_size = compressed.size();
  index.uncompressed_size = records_.size();
  scratch_.clear();
  Encoder out(scratch_);
  out.chunk(ChunkHeader{chunk_start_, chunk_end_, records_.size(), crc32(records_), index.compression}, compressed);
  index.chunk_length = scratch_.size();
  for (std::uint16_t id = 1; id < chunk_index_entries_.size(); ++id) {
    auto& entries = chunk_index_entries_[id];
    if (entries.empty()) continue;
    // (cleared once encoded: the next chunk starts its own)
    // Sorted by log time, as the spec asks of a message index (the file order breaks ties).
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    index.message_index_offsets[id] = offset_ + scratch_.size();
    out.message_index(id, entries);
    entries.clear();
  }
  index.message_index_length = scratch_.size() - index.chunk_length;
  // Written or not, the chunk is done with: a chunk that could not be written is lost (counted), and
  // the statistics count what is in the file.
  records_.clear();
  const std::uint64_t messages = open_messages();
  auto counts = std::move(chunk_messages_);
  chunk_messages_.clear();
  try {
    put(scratch_);
  } catch (...) {
    lost_ += messages;
    throw;
  }
  if (stats_.message_count == 0) {
    stats_.message_start_time = index.message_start_time;
    stats_.message_end_time = index.message_end_time;
  }
  stats_.message_start_time = std::min(stats_.message_start_time, index.message_start_time);
  stats_.message_end_time = std::max(stats_.message_end_time, index.message_end_time);
  stats_.message_count += messages;
  for (const auto& [id, n] : counts) stats_.channel_message_counts[id] += n;
  chunk_indexes_.push_back(std::move(index));
  ++stats_.chunk_count;
}

std::uint64_t McapWriter::open_messages() const {
  std::uint64_t n = 0;
  for (const auto& [id, count] : chunk_messages_) n += count;
  return n;
}

void McapWriter::put_summary() {
  std::string s;
  Encoder out(s);
  const std::uint64_t summary_start = offset_;
  std::vector<SummaryOffset> groups;
  // Each group of one opcode, with its place for the SummaryOffset records.
  auto group = [&](Op op, auto&& write_all) {
    const std::size_t before = s.size();
    write_all();
    if (s.size() > before) groups.push_back(SummaryOffset{static_cast<std::uint8_t>(op), summary_start + before, s.size() - before});
  };
  group(Op::schema, [&] {
    for (const auto& x : schemas_) out.schema(x);
  });
  group(Op::channel, [&] {
    for (const auto& x : channels_) out.channel(x);
  });
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  group(Op::statistics, [&] { out.statistics(stats_); });
  group(Op::chunk_index, [&] {
    for (const auto& x : chunk_indexes_) out.chunk_index(x);
  });
  group(Op::attachment_index, [&] {
    for (const auto& x : attachment_indexes_) out.attachment_index(x);
  });
  group(Op::metadata_index, [&] {
    for (const auto& x : metadata_indexes_) out.metadata_index(x);
  });
  const std::uint64_t summary_offset_start = summary_start + s.size();
  for (const auto& g : groups) out.summary_offset(g);
  // The footer's CRC covers the summary through the Footer's summary_offset_start field.
  out.footer(Footer{summary_start, summary_offset_start, 0});
  const std::uint32_t crc = crc32(std::string_view(s).substr(0, s.size() - 4));
  for (int i = 0; i < 4; ++i) s[s.size() - 4 + static_cast<std::size_t>(i)] = static_cast<char>((crc >> (8 * i)) & 0xFF);
  s.append(kMagic);
  put(s);
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  if (broken_) throw std::runtime_error(fmt::format("{}: a failed write could not be taken back; no summary written", path_));
  flush();
  scratch_.clear();
  Encoder(scratch_).data_end(data_crc_);  // the CRC of every byte before this record
  put(scratch_);
  put_summary();
  if (::fsync(fd_) != 0 && errno != EINVAL) throw std::runtime_error(fmt::format("cannot sync {}: {}", path_, std::strerror(errno)));
}

}  // namespace swarm::recording
