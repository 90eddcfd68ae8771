#pragma once
// Flying scenarios (seed §2.3): the leader FY00 flies the plan, followers measure bearings to the
// round's emitters through their attitude jitter and correct speed and heading by PID (libcontrol's
// FlightController), or just copy the leader when correction is off. Scored against truth in the
// leader's true formation frame (x along its track).

#include "swarm/scenario/scenario.pb.h"
#include "swarm/sim/mission.hpp"

#include <optional>
#include <vector>

namespace swarm::sim {

struct FlightSample {
  double t_s = 0.0;
  double max_slot_error_m = 0.0;
  double rms_slot_error_m = 0.0;
};

struct LegReport {
  double start_s = 0.0;
  double speed_mps = 0.0;
  double turn_rate_deg_s = 0.0;
  double peak_rms_error_m = 0.0;
  std::optional<double> settling_s;  // time after the leg starts until the RMS error stays below the threshold
};

struct FlightResult {
  std::string scenario;
  bool correction = true;
  std::vector<FlightSample> samples;     // one per time step
  std::vector<RoundRecord> rounds;       // one per emission round
  std::vector<LegReport> legs;
  double rms_error_m = 0.0;              // RMS over followers and time
  double settle_threshold_m = 0.0;
  int emissions_total = 0;
};

// `correction` overrides the scenario's controller.correction when given.
FlightResult run_flight_mission(const scenario::Scenario& s, const MissionOverrides& overrides = {},
                                std::optional<bool> correction = std::nullopt);

}  // namespace swarm::sim
