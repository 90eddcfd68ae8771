#pragma once
// Reads a recording back in the order its samples were produced, not received.
//
// A recorder hears a sample when DDS delivers it: a sample repaired after a lost packet, or from a
// writer the recorder discovered late, lands seconds after the samples produced with it. Replaying by
// receive time would republish it just as late, and a consumer would see (say) a round's measurement
// after the next round's schedule. Every SilentSwarm sample carries its producer's stamp_ns, so the
// replay can be causal instead: a record is due at its production time relative to the recording's
// start (Header.start_unix_ns), clamped to [0, receive time] (nothing is replayed before the recording
// began, and producer clocks that run ahead of the recorder's cannot delay a sample past its arrival).
//
// Memory is bounded by a reorder window: a record is released once a record received `window` later
// has been read (or at the end of the file), so a sample delayed by more than the window keeps its
// receive position.

#include "swarm/recording/recording_file.hpp"

#include <cstdint>
#include <vector>

namespace swarm::recording {

// The producer's stamp_ns of a record's sample, or 0 when it has none (a header).
std::int64_t stamp_ns(const Record& record);

// When the record is due in a replay: ns since the recording's start (see above).
std::int64_t production_ns(const Record& record, std::int64_t start_unix_ns);

class ProductionOrder {
 public:
  ProductionOrder(RecordingReader& reader, std::int64_t window_ns);
  // The next record by production time (ties: file order); false when the reader is done.
  bool next(Record& record, std::int64_t& due_ns);
  // Records held at most at once (what the reordering keeps in memory; for tests).
  [[nodiscard]] std::size_t max_held() const { return max_held_; }

 private:
  struct Held {
    std::int64_t due_ns;
    long sequence;
    Record record;
  };
  struct Later {
    bool operator()(const Held& a, const Held& b) const { return a.due_ns != b.due_ns ? a.due_ns > b.due_ns : a.sequence > b.sequence; }
  };
  RecordingReader& reader_;
  std::int64_t window_ns_;
  std::vector<Held> held_;  // a heap under Later: the earliest due record at the front
  std::int64_t last_receive_ns_ = 0;
  long sequence_ = 0;
  bool done_ = false;
  std::size_t max_held_ = 0;
};

}  // namespace swarm::recording
