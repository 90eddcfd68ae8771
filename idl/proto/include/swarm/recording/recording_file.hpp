#pragma once
// .swarmrec files (idl/proto/recording.proto): length-delimited Record messages, the first one the
// Header. Every record is followed by the CRC-32 of its bytes (4 bytes, little endian, since version
// 2), so that a flipped byte anywhere is found. Version 3: a round's estimates and commands are one
// record each (versions 1 and 2 are refused with that reason). The writer
// hands every record to the kernel as it comes (one write(2) per record), so a recorder killed with
// -9 loses at most the record being written; the reader takes a file up to its last whole record
// and says where it was cut, names the byte offset and the kind of anything corrupt, and with
// `salvage` skips from a damaged record to the next one whose length and checksum are right.

#include "swarm/recording/recording.pb.h"

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace swarm::recording {

inline constexpr const char* kMagic = "silentswarm-recording";
// 3: a round's estimates and a round's (or step's) commands are one record each. 1 (no checksums)
// and 2 held them per drone in fields this version no longer has: refused with that reason.
inline constexpr std::uint32_t kVersion = 3;
// A record larger than this is taken for a corrupt length prefix (the largest sample, a status of
// 1024 drones, is about 60 kB).
inline constexpr std::uint64_t kMaxRecordBytes = 16u << 20;

class RecordingWriter {
 public:
  // Creates (or truncates) `path` and writes `header` as the first record. Throws
  // std::runtime_error naming the file when it cannot.
  RecordingWriter(const std::string& path, Header header);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  // Appends one record (one write(2) call). Throws std::runtime_error when the write fails.
  void append(const Record& record);

  [[nodiscard]] long records() const { return records_; }
  [[nodiscard]] std::uint64_t bytes() const { return bytes_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  long records_ = 0;
  std::uint64_t bytes_ = 0;
  std::string buffer_;
};

// One damaged stretch found by a salvaging reader: where it starts, what was wrong, and how many
// bytes were skipped to the next good record (or to the end).
struct Damage {
  std::uint64_t offset = 0;
  std::string kind;  // checksum_mismatch, bad_length, not_a_record, second_header
  std::uint64_t skipped_bytes = 0;
};

class RecordingReader {
 public:
  // Opens `path` and reads its header. Check error() before reading on. `salvage`: a damaged record
  // is noted in damage() and skipped instead of ending the reading.
  explicit RecordingReader(const std::string& path, bool salvage = false);

  // The next sample record; false at the end of the file, at a cut-off tail (truncated()) or at a
  // corrupt record (error()).
  bool next(Record& record);

  [[nodiscard]] const Header& header() const { return header_; }
  // Why reading stopped early: "FILE: corrupt record at byte N: ...", or not a recording at all.
  [[nodiscard]] const std::optional<std::string>& error() const { return error_; }
  // The file ends inside a record: everything up to `offset()` (the end of the last whole record)
  // was read. Expected after a recorder was killed.
  [[nodiscard]] bool truncated() const { return truncated_; }
  // Byte offset just after the last whole record read.
  [[nodiscard]] std::uint64_t offset() const { return offset_; }
  [[nodiscard]] std::uint64_t file_bytes() const { return file_bytes_; }
  [[nodiscard]] long records() const { return records_; }
  // One line for a user: records read, and how the file ended.
  [[nodiscard]] std::string summary() const;
  [[nodiscard]] const std::vector<Damage>& damage() const { return damage_; }

 private:
  enum class Frame { ok, end, truncated, corrupt };
  // Reads the frame at offset_; on `corrupt` sets `kind_` and `why_` and leaves offset_ at its start.
  Frame read_frame(Record& record);
  // Salvage: from the damaged frame at offset_, the next offset where a whole frame checks out.
  // `cut`: the frame ran past the end of the file; finding nothing after it is a cut, not damage.
  bool resync(bool cut = false);

  std::string path_;
  std::ifstream in_;
  Header header_;
  std::optional<std::string> error_;
  bool truncated_ = false;
  std::uint64_t offset_ = 0;
  std::uint64_t file_bytes_ = 0;
  long records_ = 0;
  std::string buffer_;
  std::uint32_t version_ = 0;  // 0 while reading the header
  bool salvage_ = false;
  std::string kind_, why_;
  std::vector<Damage> damage_;
};

}  // namespace swarm::recording
