#include "swarm/recording/production_order.hpp"

#include <algorithm>

namespace swarm::recording {

std::int64_t stamp_ns(const Record& r) {
  switch (r.sample_case()) {
    case Record::kEmitterSchedule: return r.emitter_schedule().stamp_ns();
    case Record::kEmitterAnnouncement: return r.emitter_announcement().stamp_ns();
    case Record::kBearingMeasurement: return r.bearing_measurement().stamp_ns();
    case Record::kPositionEstimates: return r.position_estimates().stamp_ns();
    case Record::kMotionCommands: return r.motion_commands().stamp_ns();
    case Record::kFormationStatus: return r.formation_status().stamp_ns();
    case Record::kGroundTruth: return r.ground_truth().stamp_ns();
    case Record::kEmission: return r.emission().stamp_ns();
    case Record::kImuState: return r.imu_state().stamp_ns();
    case Record::kHeader:
    case Record::SAMPLE_NOT_SET: break;
  }
  return 0;
}

std::int64_t production_ns(const Record& r, std::int64_t start_unix_ns) {
  const std::int64_t stamp = stamp_ns(r);
  if (stamp <= 0) return r.receive_ns();  // no producer time: as received
  return std::clamp<std::int64_t>(stamp - start_unix_ns, 0, r.receive_ns());
}

ProductionOrder::ProductionOrder(RecordingReader& reader, std::int64_t window_ns) : reader_(reader), window_ns_(std::max<std::int64_t>(window_ns, 0)) {}

bool ProductionOrder::next(Record& record, std::int64_t& due_ns) {
  // Read ahead until the earliest held record can no longer be overtaken by one received within the window.
  while (!done_ && (held_.empty() || last_receive_ns_ - held_.front().due_ns < window_ns_)) {
    Held h{0, sequence_++, {}};
    if (!reader_.next(h.record)) {
      done_ = true;
      break;
    }
    last_receive_ns_ = std::max(last_receive_ns_, h.record.receive_ns());
    h.due_ns = production_ns(h.record, reader_.header().start_unix_ns());
    held_.push_back(std::move(h));
    std::push_heap(held_.begin(), held_.end(), Later{});
    max_held_ = std::max(max_held_, held_.size());
  }
  if (held_.empty()) return false;
  std::pop_heap(held_.begin(), held_.end(), Later{});
  record = std::move(held_.back().record);
  due_ns = held_.back().due_ns;
  held_.pop_back();
  return true;
}

}  // namespace swarm::recording
