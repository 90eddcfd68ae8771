#include "swarm/recording/production_order.hpp"

#include <algorithm>
#include <limits>

namespace swarm::recording {

namespace {

// ns from `start` to `t` (0 before it), saturated: times come from the file.
std::int64_t since(std::uint64_t t, std::uint64_t start) {
  const std::uint64_t d = t > start ? t - start : 0;
  return static_cast<std::int64_t>(std::min<std::uint64_t>(d, std::numeric_limits<std::int64_t>::max()));
}

}  // namespace

std::int64_t production_ns(const mcap::MessageHeader& h, std::uint64_t start_ns) {
  const std::int64_t receive = since(h.log_time, start_ns);
  if (h.publish_time == 0) return receive;  // no writer time: as received
  return std::min(since(h.publish_time, start_ns), receive);
}

ProductionOrder::ProductionOrder(std::uint64_t start_ns, std::int64_t window_ns) : start_ns_(start_ns), window_ns_(std::max<std::int64_t>(window_ns, 0)) {}

void ProductionOrder::push(const Message& m) {
  Held h{sequence_++, DueMessage{production_ns(m.header, start_ns_), m.channel, m.header, {m.data.begin(), m.data.end()}}};
  last_receive_ns_ = std::max(last_receive_ns_, since(m.header.log_time, start_ns_));
  held_.push_back(std::move(h));
  std::push_heap(held_.begin(), held_.end(), Later{});
  max_held_ = std::max(max_held_, held_.size());
}

bool ProductionOrder::pop(DueMessage& out, bool draining) {
  if (held_.empty()) return false;
  // The earliest held message can still be overtaken by one received within the window after it.
  if (!draining && last_receive_ns_ - held_.front().message.due_ns < window_ns_) return false;
  std::pop_heap(held_.begin(), held_.end(), Later{});
  out = std::move(held_.back().message);
  held_.pop_back();
  return true;
}

}  // namespace swarm::recording
