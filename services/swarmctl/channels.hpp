#pragma once
// Every channel SilentSwarm carries, in one table: its DDS topic (name, type and QoS, topics.hpp)
// and its field in a recording (recording.proto). The recorder, replay, echo and info all iterate
// this table, so a topic added or changed is changed here (and in swarm.idl and recording.proto),
// not in a list of its own in each of them.

#include "swarm/dds/topics.hpp"
#include "swarm/recording/recording.pb.h"

#include <string>
#include <string_view>

namespace swarm::cli {

template <class T, class Proto>
struct Channel {
  using Topic = T;
  using Sample = typename T::Type;
  const T& topic;
  const Proto& (recording::Record::*get)() const;
  bool (recording::Record::*has)() const;
  Proto* (recording::Record::*set)();
};

template <class T, class Proto>
constexpr Channel<T, Proto> channel(const T& topic, const Proto& (recording::Record::*get)() const, bool (recording::Record::*has)() const,
                                    Proto* (recording::Record::*set)()) {
  return {topic, get, has, set};
}

// Calls f(channel) for every channel, in the order of the data flow.
template <class F>
void for_each_channel(F&& f) {
  using R = recording::Record;
  f(channel(dds::kEmitterSchedule, &R::emitter_schedule, &R::has_emitter_schedule, &R::mutable_emitter_schedule));
  f(channel(dds::kEmitterAnnouncement, &R::emitter_announcement, &R::has_emitter_announcement, &R::mutable_emitter_announcement));
  f(channel(dds::kBearingMeasurement, &R::bearing_measurement, &R::has_bearing_measurement, &R::mutable_bearing_measurement));
  f(channel(dds::kPositionEstimates, &R::position_estimates, &R::has_position_estimates, &R::mutable_position_estimates));
  f(channel(dds::kMotionCommands, &R::motion_commands, &R::has_motion_commands, &R::mutable_motion_commands));
  f(channel(dds::kImuState, &R::imu_state, &R::has_imu_state, &R::mutable_imu_state));
  f(channel(dds::kFormationStatus, &R::formation_status, &R::has_formation_status, &R::mutable_formation_status));
  f(channel(dds::kGroundTruth, &R::ground_truth, &R::has_ground_truth, &R::mutable_ground_truth));
  f(channel(dds::kEmission, &R::emission, &R::has_emission, &R::mutable_emission));
}

// "swarm/emitter_schedule, ..., sim/emission": for messages that list what is known.
inline std::string channel_names() {
  std::string names;
  for_each_channel([&](const auto& c) { names += (names.empty() ? "" : ", ") + std::string(c.topic.name); });
  return names;
}

}  // namespace swarm::cli
