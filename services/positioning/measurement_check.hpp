#pragma once
// Positioning's check of one received bearing measurement, on its own (no participant): the service
// runs it on every sample, and the fuzzer (tests/fuzz) on arbitrary bytes decoded as a sample.

#include "swarm/control/formation.hpp"
#include "swarm/msg/swarm.h"
#include "swarm/positioning/measurement.hpp"

#include <optional>
#include <string>
#include <utility>

namespace swarm::positioning_service {

struct MeasurementContext {
  int last_done = 0;        // rounds up to this one are estimated
  int last_scheduled = 0;
  bool joined = false;      // a schedule was heard: rounds far ahead of it are refused
  int max_rounds_ahead = 2; // measurements may overtake their schedule by this much
  const msg::EmitterSchedule* schedule = nullptr;  // the round's schedule, when it came
  bool duplicate = false;   // this receiver's measurement of the round is already accepted
};

// (reason, detail) when the sample cannot be used: unknown_receiver, stale_round, future_round,
// malformed, wrong_model, invalid_angle, invalid_odometry, duplicate, not_a_listener.
std::optional<std::pair<std::string, std::string>> check_measurement(const msg::BearingMeasurement& m, const control::Formation& formation,
                                                                     positioning::MeasurementModel model, const MeasurementContext& context);

}  // namespace swarm::positioning_service
