#include "swarm/recording/recording_file.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <zlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace swarm::recording {
namespace {

// zlib's CRC-32 of a record's bytes (the checksum of version 2).
std::uint32_t checksum(const std::string& bytes) {
  return static_cast<std::uint32_t>(::crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

std::uint32_t get_u32(const std::uint8_t* b) {
  return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 | static_cast<std::uint32_t>(b[2]) << 16 |
         static_cast<std::uint32_t>(b[3]) << 24;
}

// The magic, or the magic with a byte or two damaged, somewhere in the first bytes: a recording
// whose header is hurt, not a foreign file.
bool near_magic(const std::string& head) {
  const std::string magic = kMagic;
  for (std::size_t at = 0; at + magic.size() <= head.size(); ++at) {
    int differ = 0;
    for (std::size_t i = 0; i < magic.size() && differ <= 2; ++i) differ += head[at + i] != magic[i];
    if (differ <= 2) return true;
  }
  return false;
}

void put_varint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}

}  // namespace

RecordingWriter::RecordingWriter(const std::string& path, Header header) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(fmt::format("cannot create recording {}: {}", path, std::strerror(errno)));
  header.set_magic(kMagic);
  header.set_version(kVersion);
  Record first;
  *first.mutable_header() = std::move(header);
  append(first);
  records_ = 0;  // the header is not a sample
}

RecordingWriter::~RecordingWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void RecordingWriter::append(const Record& record) {
  buffer_.clear();
  put_varint(buffer_, record.ByteSizeLong());
  const std::size_t head = buffer_.size();
  buffer_.resize(head + record.ByteSizeLong());
  record.SerializeWithCachedSizesToArray(reinterpret_cast<std::uint8_t*>(buffer_.data() + head));
  put_u32(buffer_, checksum(buffer_.substr(head)));
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(fmt::format("cannot write recording {}: {}", path_, std::strerror(errno)));
    done += static_cast<std::size_t>(n);
  }
  bytes_ += buffer_.size();
  ++records_;
}

RecordingReader::RecordingReader(const std::string& path, bool salvage) : path_(path), in_(path, std::ios::binary), salvage_(salvage) {
  std::error_code ec;
  file_bytes_ = std::filesystem::file_size(path, ec);
  if (!in_ || ec) {
    error_ = fmt::format("{}: cannot open ({})", path, ec ? ec.message() : std::strerror(errno));
    return;
  }
  if (file_bytes_ == 0) {
    error_ = fmt::format("{}: empty file, not a SilentSwarm recording", path);
    return;
  }
  // The header decides the version, and with it whether frames carry a checksum: read it without
  // one, then check the checksum a version-2 header must have.
  Record first;
  const Frame f = read_frame(first);
  const bool header = f == Frame::ok && first.has_header() && first.header().magic() == kMagic;
  if (!header) {
    // A damaged header still holds the magic near the start; a foreign file does not.
    in_.clear();
    in_.seekg(0);
    std::string head(256, '\0');
    in_.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in_.gcount()));
    if (near_magic(head))
      error_ = fmt::format("{}: corrupt header at byte 0: {}", path, f == Frame::corrupt ? why_ : "the header record does not parse");
    else
      error_ = fmt::format("{}: not a SilentSwarm recording (no '{}' header at byte 0)", path, kMagic);
    return;
  }
  version_ = first.header().version();
  if (version_ == 1 || version_ == 2) {
    error_ = fmt::format("{}: recording version {} holds estimates and commands one sample per drone, as swarmctl did before they were one "
                         "sample per round (this swarmctl reads version {})",
                         path, version_, kVersion);
    return;
  }
  if (version_ != kVersion) {
    error_ = fmt::format("{}: recording version {} (this swarmctl reads version {})", path, version_, kVersion);
    return;
  }
  if (version_ >= 2) {
    std::uint8_t crc[4];
    in_.read(reinterpret_cast<char*>(crc), 4);
    if (in_.gcount() != 4) {
      truncated_ = true;
      return;
    }
    if (get_u32(crc) != checksum(buffer_)) {
      error_ = fmt::format("{}: corrupt header at byte 0: checksum mismatch", path);
      return;
    }
    offset_ += 4;
  }
  header_ = first.header();
}

RecordingReader::Frame RecordingReader::read_frame(Record& record) {
  const std::uint64_t start = offset_;
  auto corrupt = [&](const char* kind, std::string why) {
    kind_ = kind;
    why_ = std::move(why);
    error_ = fmt::format("{}: corrupt record at byte {}: {}", path_, start, why_);
    return Frame::corrupt;
  };
  // Length prefix: a varint of at most 10 bytes.
  std::uint64_t length = 0;
  int shift = 0;
  std::uint64_t prefix = 0;
  while (true) {
    const int c = in_.get();
    if (c == EOF) return prefix == 0 ? Frame::end : Frame::truncated;
    ++prefix;
    length |= static_cast<std::uint64_t>(c & 0x7f) << shift;
    if (!(c & 0x80)) break;
    shift += 7;
    if (shift > 63) return corrupt("bad_length", "length prefix longer than 10 bytes");
  }
  if (length > kMaxRecordBytes) return corrupt("bad_length", fmt::format("length {} exceeds {} bytes", length, kMaxRecordBytes));
  // Every record the writer makes has a topic or a header: a zero length is zeroed bytes (a
  // preallocated or crash-zeroed tail), whose CRC-32 of nothing would otherwise check out.
  if (length == 0) return corrupt("bad_length", "a record of length 0");
  // Past the end of the file: a cut when salvaging finds nothing after it, else a bad length.
  if (file_bytes_ && start + prefix + length > file_bytes_) return Frame::truncated;
  buffer_.resize(length);
  in_.read(buffer_.data(), static_cast<std::streamsize>(length));
  if (static_cast<std::uint64_t>(in_.gcount()) != length) return Frame::truncated;
  std::uint64_t tail = 0;
  if (version_ >= 2) {  // the header's own checksum is checked by the constructor
    std::uint8_t crc[4];
    in_.read(reinterpret_cast<char*>(crc), 4);
    if (in_.gcount() != 4) return Frame::truncated;
    if (get_u32(crc) != checksum(buffer_)) return corrupt("checksum_mismatch", fmt::format("checksum mismatch over its {} bytes", length));
    tail = 4;
  }
  if (!record.ParseFromString(buffer_)) return corrupt("not_a_record", fmt::format("{} bytes that are not a Record", length));
  offset_ += prefix + length + tail;
  return Frame::ok;
}

bool RecordingReader::resync(bool cut) {
  // Try every later byte as the start of a frame; a wrong start passes the length bound and the
  // CRC-32 by chance about once in 4 billion. (A probe past the end of the file stops at its
  // length, before reading.)
  const std::uint64_t damaged = offset_;
  const std::string kind = kind_;  // the probes overwrite it
  for (std::uint64_t at = damaged + 1; at < file_bytes_; ++at) {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at));
    offset_ = at;
    Record probe;
    if (read_frame(probe) == Frame::ok && !probe.has_header()) {
      error_.reset();
      damage_.push_back({damaged, kind, at - damaged});
      in_.clear();
      in_.seekg(static_cast<std::streamoff>(at));
      offset_ = at;
      return true;
    }
  }
  error_.reset();
  if (cut) {  // nothing whole after it: the file really ends inside this record
    offset_ = damaged;
    return false;
  }
  damage_.push_back({damaged, kind, file_bytes_ - damaged});
  offset_ = file_bytes_;
  return false;
}

bool RecordingReader::next(Record& record) {
  while (!error_ && !truncated_) {
    const std::uint64_t frame_start = offset_;
    switch (read_frame(record)) {
      case Frame::ok:
        if (record.has_header()) {
          // Where the second header starts (as read: its bytes need not re-serialise to the same size).
          kind_ = "second_header";
          why_ = "a second header";
          offset_ = frame_start;
          error_ = fmt::format("{}: corrupt record at byte {}: a second header", path_, offset_);
          if (salvage_ && version_ >= 2 && resync()) continue;
          return false;
        }
        ++records_;
        return true;
      case Frame::truncated: {
        // A length that runs past the end may be a damaged prefix with good records after it
        // (version 2 can tell: a later frame checks out); otherwise the file was cut here.
        const std::uint64_t at = offset_;
        kind_ = "bad_length";
        if (version_ >= 2 && resync(true)) {
          if (salvage_) continue;
          error_ = fmt::format("{}: corrupt record at byte {}: its length runs past the end of the file, and whole records follow", path_, at);
          return false;
        }
        truncated_ = true;
        return false;
      }
      case Frame::end:
        return false;
      case Frame::corrupt:
        // Version 1 has no checksums: nothing to find the next record by.
        if (salvage_ && version_ >= 2 && resync()) continue;
        return false;
    }
  }
  return false;
}

std::string RecordingReader::summary() const {
  std::string damaged;
  if (!damage_.empty()) {
    std::uint64_t bytes = 0;
    for (const Damage& d : damage_) bytes += d.skipped_bytes;
    damaged = fmt::format("; salvaged past {} damaged stretch(es), {} bytes skipped", damage_.size(), bytes);
  }
  if (error_) return fmt::format("{} ({} records read before it)", *error_, records_);
  if (truncated_)
    return fmt::format("{}: {} records; the file is cut off at byte {} of a record starting at byte {} (read up to there){}", path_,
                       records_, file_bytes_, offset_, damaged);
  return fmt::format("{}: {} records, {} bytes{}", path_, records_, file_bytes_, damaged);
}

}  // namespace swarm::recording
