#pragma once
// Every topic of SilentSwarm, its type and its QoS, in one place. Writers and readers of a topic
// take their QoS from here, so they always match (docs/design.md "Topics" documents the same table).
//
//   swarm/emitter_schedule      formation → all          RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1
//   swarm/emitter_announcement  emitting drone → pos.    RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 64, liveliness lease
//   swarm/bearing_measurement   receiving drone → pos.   RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 4 per receiver, liveliness lease
//   swarm/position_estimates    positioning → formation  RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 16 (one sample per round)
//   swarm/motion_commands       formation → drones       RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 16 (one sample per round or step)
//                               (16 rounds of history: a restarted drone or formation finds its last
//                               command or fix there)
//
// TRANSIENT_LOCAL on the per-round topics too: endpoints of two peers match some time after the
// peers discover each other, and a sample written in between would otherwise be lost to that
// reader (a round-1 measurement missing, positioning waiting for its deadline). Stale rounds
// a late reader receives are discarded by round number.
//   swarm/formation_status      formation → all          RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1
//   swarm/imu_state             drone → formation        RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 4 per drone, liveliness lease
//   sim/ground_truth            simulated drone → sim    RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 64 per drone
//                               (a pose per control step: at --time-scale 40 a scorer descheduled for
//                               20 ms falls 8 behind, and a sample lost on the way is repaired only
//                               while the writer's history holds it, or the step is scored without it)
//   sim/emission                simulated emitter → simulated receivers: the signal (the emitter's true
//                               pose when it emits)      RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 8 per drone
// The simulated signal has a topic of its own rather than a content filter on sim/ground_truth: Fast
// DDS 2.9 evaluates an SQL filter through DynamicData for every sample and reader, and a receiver
// needs the signals only.

#include "swarm/msg/swarmPubSubTypes.h"

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <chrono>
#include <string>
#include <string_view>

namespace swarm::dds {

// A topic: its name, its generated type support, and its QoS.
template <class Msg, class Support>
struct Topic {
  using Type = Msg;
  using TypeSupport = Support;
  std::string_view name;
  int depth = 1;                  // KEEP_LAST depth (per instance for keyed topics)
  bool transient_local = false;   // late joiners receive the last sample
  bool liveliness = false;        // writers assert liveliness with kLivelinessLease
};

// A drone whose writers stop asserting liveliness for this long is presumed dead.
inline constexpr std::chrono::milliseconds kLivelinessLease{1500};
// Every participant announces itself at least this often: a restarted peer finds it again within it
// (participant.cpp).
inline constexpr std::chrono::milliseconds kAnnouncementPeriod{500};

inline constexpr Topic<msg::EmitterSchedule, msg::EmitterSchedulePubSubType> kEmitterSchedule{"swarm/emitter_schedule", 1, true, false};
inline constexpr Topic<msg::EmitterAnnouncement, msg::EmitterAnnouncementPubSubType> kEmitterAnnouncement{"swarm/emitter_announcement", 64, true, true};
inline constexpr Topic<msg::BearingMeasurement, msg::BearingMeasurementPubSubType> kBearingMeasurement{"swarm/bearing_measurement", 4, true, true};
inline constexpr Topic<msg::PositionEstimates, msg::PositionEstimatesPubSubType> kPositionEstimates{"swarm/position_estimates", 16, true, false};
inline constexpr Topic<msg::MotionCommands, msg::MotionCommandsPubSubType> kMotionCommands{"swarm/motion_commands", 16, true, false};
inline constexpr Topic<msg::FormationStatus, msg::FormationStatusPubSubType> kFormationStatus{"swarm/formation_status", 1, true, false};
inline constexpr Topic<msg::GroundTruth, msg::GroundTruthPubSubType> kGroundTruth{"sim/ground_truth", 64, true, false};
inline constexpr Topic<msg::GroundTruth, msg::GroundTruthPubSubType> kEmission{"sim/emission", 8, true, false};
// Flying: every drone's IMU after each control step (the formation's control loop waits for them).
inline constexpr Topic<msg::ImuState, msg::ImuStatePubSubType> kImuState{"swarm/imu_state", 4, true, true};

// Every topic, in the order of the data flow: the one list the recorder, replay and live echo
// iterate (a topic added here is recorded, replayed and printed; its type comes from swarm.idl).
// `info` and `echo --from` go by the channels a recording holds.
template <class F>
void for_each_topic(F&& f) {
  f(kEmitterSchedule);
  f(kEmitterAnnouncement);
  f(kBearingMeasurement);
  f(kPositionEstimates);
  f(kMotionCommands);
  f(kImuState);
  f(kFormationStatus);
  f(kGroundTruth);
  f(kEmission);
}

// The DDS type name of a topic ("swarm::msg::PositionEstimates"): what its IDL calls it.
template <class T>
std::string type_name(const T&) {
  return typename T::TypeSupport().getName();
}

// "swarm/emitter_schedule, ..., sim/emission": for messages that list what is known.
inline std::string topic_names() {
  std::string names;
  for_each_topic([&](const auto& t) { names += (names.empty() ? "" : ", ") + std::string(t.name); });
  return names;
}

// Room for one instance per drone of the largest formation (Fast DDS defaults to 10 instances).
inline constexpr int kMaxInstances = 1024;

inline eprosima::fastrtps::Duration_t seconds(std::chrono::milliseconds ms) {
  return eprosima::fastrtps::Duration_t(static_cast<double>(ms.count()) / 1000.0);
}

// What writers and readers of a topic share (a DataWriterQos or a DataReaderQos).
template <class Q, class T>
Q endpoint_qos(const T& topic, Q q) {
  using namespace eprosima::fastdds::dds;
  q.reliability().kind = RELIABLE_RELIABILITY_QOS;
  q.durability().kind = topic.transient_local ? TRANSIENT_LOCAL_DURABILITY_QOS : VOLATILE_DURABILITY_QOS;
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = topic.depth;
  // Samples are allocated at their real size, not the IDL bounds (a schedule may name 1024 drones).
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  q.resource_limits().max_instances = kMaxInstances;
  q.resource_limits().max_samples_per_instance = topic.depth;
  q.resource_limits().max_samples = kMaxInstances * topic.depth;
  q.resource_limits().allocated_samples = 16;
  if (topic.liveliness) {
    q.liveliness().kind = AUTOMATIC_LIVELINESS_QOS;
    q.liveliness().lease_duration = seconds(kLivelinessLease);
  }
  return q;
}

// A reliable writer repairs a lost sample when a reader answers its heartbeat. Fast DDS's default
// period is 3 s, longer than positioning's 2 s round deadline: one lost measurement would cost a round.
inline constexpr std::chrono::milliseconds kHeartbeatPeriod{100};

template <class T>
eprosima::fastdds::dds::DataWriterQos writer_qos(const T& topic, eprosima::fastdds::dds::DataWriterQos q) {
  q = endpoint_qos(topic, std::move(q));
  q.reliable_writer_qos().times.heartbeatPeriod = seconds(kHeartbeatPeriod);
  if (topic.liveliness) q.liveliness().announcement_period = seconds(kLivelinessLease / 3);
  return q;
}

template <class T>
eprosima::fastdds::dds::DataReaderQos reader_qos(const T& topic, eprosima::fastdds::dds::DataReaderQos q) {
  return endpoint_qos(topic, std::move(q));
}

}  // namespace swarm::dds
