#pragma once
// Between the wire (swarm::msg) and libcontrol/libpositioning. Conversions copy doubles unchanged,
// so a mission through DDS computes exactly what the in-process mission computes.

#include "swarm/control/adjustment.hpp"
#include "swarm/control/estimator.hpp"
#include "swarm/control/mission.hpp"
#include "swarm/dds/schedule.hpp"
#include "swarm/msg/swarm.h"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace swarm::dds {

std::int64_t now_ns();

inline msg::Vec2 to_msg(const positioning::Vec2& v) {
  msg::Vec2 m;
  m.x(v.x());
  m.y(v.y());
  return m;
}
inline positioning::Vec2 from_msg(const msg::Vec2& m) { return {m.x(), m.y()}; }

// The controller's belief, as scheduled, and back.
msg::DronePrior to_msg(int drone, const control::DroneBelief& belief);
control::DroneBelief from_msg(const msg::DronePrior& prior);

// An error code name of libpositioning/libcontrol ("too_few_emitters", ...) as a status, and back.
msg::EstimateStatus status_from_code(std::string_view code);
std::string_view status_name(msg::EstimateStatus status);
// What the formation's coordinators take from positioning: a fix, a reference, or why there is none.
control::EstimateReport to_report(const msg::PositionEstimate& e, const control::Formation& formation);

msg::PositionEstimate to_msg(int round, const control::DroneFix& fix);
// The part of an estimate the controller uses (status OK only).
control::DroneFix from_msg(const msg::PositionEstimate& estimate, const control::Formation& formation);


// The source name libpositioning gets for a signal positioning could not attribute.
std::string anonymous_source(std::uint32_t signal);

std::string_view phase_name(msg::FormationPhase phase);
std::string_view state_name(msg::DroneState state);

// A member of the formation as FormationStatus reports it (both coordinators' MemberState).
msg::DroneState to_msg(control::MemberState state);

// An estimate's integrity state ("ok", "unavailable", "alert"), both ways.
msg::IntegrityState to_msg(positioning::IntegrityState state);
positioning::IntegrityState from_msg(msg::IntegrityState state);
std::string_view integrity_name(msg::IntegrityState state);

}  // namespace swarm::dds
