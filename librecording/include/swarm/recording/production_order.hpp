#pragma once
// A recording's messages in the order they were produced, not received.
//
// A recorder hears a sample when DDS delivers it: a sample repaired after a lost packet, or from a
// writer the recorder discovered late, lands seconds after the samples produced with it. Replaying by
// receive time (log_time) would republish it just as late, and a consumer would see (say) a round's
// measurement after the next round's schedule. Every recorded message carries its writer's source
// timestamp (publish_time), so the replay can be causal instead: a message is due at its publish
// time relative to the recording's start, clamped to [0, its log time] (nothing is replayed before
// the recording began, and writer clocks that run ahead of the recorder's cannot delay a message past
// its arrival).
//
// Memory is bounded by a reorder window: a message is released once one received `window` later has
// been pushed (or at the end), so a message delayed by more than the window keeps its receive place.

#include "swarm/recording/mcap_reader.hpp"

#include <cstdint>
#include <vector>

namespace swarm::recording {

// A message taken out of the file (its bytes copied) with the time it is due, ns from the start.
struct DueMessage {
  std::int64_t due_ns = 0;
  const mcap::Channel* channel = nullptr;
  mcap::MessageHeader header;
  std::vector<std::uint8_t> data;
};

// When a message is due in a replay: ns since `start_ns` (see above).
std::int64_t production_ns(const mcap::MessageHeader& h, std::uint64_t start_ns);

class ProductionOrder {
 public:
  ProductionOrder(std::uint64_t start_ns, std::int64_t window_ns);
  // Messages in file order (log time).
  void push(const Message& m);
  // The next message by production time (ties: push order) that no later push can precede; with
  // `draining` (every message pushed), the next one left. False when there is none yet.
  bool pop(DueMessage& out, bool draining = false);
  // Messages held at most at once (what the reordering keeps in memory; for tests).
  [[nodiscard]] std::size_t max_held() const { return max_held_; }

 private:
  struct Held {
    long sequence;
    DueMessage message;
  };
  struct Later {
    bool operator()(const Held& a, const Held& b) const {
      return a.message.due_ns != b.message.due_ns ? a.message.due_ns > b.message.due_ns : a.sequence > b.sequence;
    }
  };
  std::uint64_t start_ns_;
  std::int64_t window_ns_;
  std::vector<Held> held_;  // a heap under Later: the earliest due at the front
  std::int64_t last_receive_ns_ = 0;
  long sequence_ = 0;
  std::size_t max_held_ = 0;
};

}  // namespace swarm::recording
