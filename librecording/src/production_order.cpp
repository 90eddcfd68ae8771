#include "swarm/recording/production_order.hpp"

#include <algorithm>

namespace swarm::recording {

std::int64_t production_ns(const mcap::MessageHeader& h, std::uint64_t start_ns) {
  const auto receive = static_cast<std::int64_t>(h.log_time - std::min(h.log_time, start_ns));
  if (h.publish_time == 0) return receive;  // no writer time: as received
  const auto publish = static_cast<std::int64_t>(h.publish_time) - static_cast<std::int64_t>(start_ns);
  return std::clamp<std::int64_t>(publish, 0, receive);
}

ProductionOrder::ProductionOrder(std::uint64_t start_ns, std::int64_t window_ns) : start_ns_(start_ns), window_ns_(std::max<std::int64_t>(window_ns, 0)) {}

void ProductionOrder::push(const Message& m) {
  Held h{sequence_++, DueMessage{production_ns(m.header, start_ns_), m.channel, m.header, {m.data.begin(), m.data.end()}}};
  last_receive_ns_ = std::max(last_receive_ns_, static_cast<std::int64_t>(m.header.log_time - std::min(m.header.log_time, start_ns_)));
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
