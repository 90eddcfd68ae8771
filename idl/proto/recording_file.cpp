#include "swarm/recording/recording_file.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace swarm::recording {
namespace {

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

RecordingReader::RecordingReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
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
  Record first;
  const Frame f = read_frame(first);
  if (f != Frame::ok || !first.has_header() || first.header().magic() != kMagic) {
    error_ = fmt::format("{}: not a SilentSwarm recording (no '{}' header at byte 0)", path, kMagic);
    return;
  }
  if (first.header().version() != kVersion) {
    error_ = fmt::format("{}: recording version {} (this swarmctl reads version {})", path, first.header().version(), kVersion);
    return;
  }
  header_ = first.header();
}

RecordingReader::Frame RecordingReader::read_frame(Record& record) {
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
    if (shift > 63) {
      error_ = fmt::format("{}: corrupt record at byte {}: length prefix longer than 10 bytes", path_, offset_);
      return Frame::corrupt;
    }
  }
  if (length > kMaxRecordBytes) {
    error_ = fmt::format("{}: corrupt record at byte {}: length {} exceeds {} bytes", path_, offset_, length, kMaxRecordBytes);
    return Frame::corrupt;
  }
  buffer_.resize(length);
  in_.read(buffer_.data(), static_cast<std::streamsize>(length));
  if (static_cast<std::uint64_t>(in_.gcount()) != length) return Frame::truncated;
  if (!record.ParseFromString(buffer_)) {
    error_ = fmt::format("{}: corrupt record at byte {}: {} bytes that are not a Record", path_, offset_, length);
    return Frame::corrupt;
  }
  offset_ += prefix + length;
  return Frame::ok;
}

bool RecordingReader::next(Record& record) {
  if (error_ || truncated_) return false;
  switch (read_frame(record)) {
    case Frame::ok:
      if (record.has_header()) {
        error_ = fmt::format("{}: corrupt record at byte {}: a second header", path_, offset_);
        return false;
      }
      ++records_;
      return true;
    case Frame::truncated:
      truncated_ = true;
      return false;
    case Frame::end:
    case Frame::corrupt:
      return false;
  }
  return false;
}

std::string RecordingReader::summary() const {
  if (error_) return fmt::format("{} ({} records read before it)", *error_, records_);
  if (truncated_)
    return fmt::format("{}: {} records; the file is cut off at byte {} of a record starting at byte {} (read up to there)", path_,
                       records_, file_bytes_, offset_);
  return fmt::format("{}: {} records, {} bytes", path_, records_, file_bytes_);
}

}  // namespace swarm::recording
