#pragma once
// Samples of the DDS topics (swarm.idl) to and from their recording messages (recording.proto):
// field by field, lossless (doubles as they are, NaN included, enums by number), so a replayed
// recording publishes exactly what was recorded.

#include "swarm/msg/swarm.h"
#include "swarm/recording/recording.pb.h"

namespace swarm::cli {

recording::EmitterSchedule to_proto(const msg::EmitterSchedule& m);
recording::EmitterAnnouncement to_proto(const msg::EmitterAnnouncement& m);
recording::BearingMeasurement to_proto(const msg::BearingMeasurement& m);
recording::PositionEstimate to_proto(const msg::PositionEstimate& m);
recording::PositionEstimates to_proto(const msg::PositionEstimates& m);
recording::MotionCommand to_proto(const msg::MotionCommand& m);
recording::MotionCommands to_proto(const msg::MotionCommands& m);
recording::FormationStatus to_proto(const msg::FormationStatus& m);
recording::GroundTruth to_proto(const msg::GroundTruth& m);
recording::ImuState to_proto(const msg::ImuState& m);

msg::EmitterSchedule from_proto(const recording::EmitterSchedule& p);
msg::EmitterAnnouncement from_proto(const recording::EmitterAnnouncement& p);
msg::BearingMeasurement from_proto(const recording::BearingMeasurement& p);
msg::PositionEstimate from_proto(const recording::PositionEstimate& p);
msg::PositionEstimates from_proto(const recording::PositionEstimates& p);
msg::MotionCommand from_proto(const recording::MotionCommand& p);
msg::MotionCommands from_proto(const recording::MotionCommands& p);
msg::FormationStatus from_proto(const recording::FormationStatus& p);
msg::GroundTruth from_proto(const recording::GroundTruth& p);
msg::ImuState from_proto(const recording::ImuState& p);

}  // namespace swarm::cli
