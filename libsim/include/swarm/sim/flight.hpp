#pragma once
// Flying scenarios (seed §2.3), offline: the simulator flies the bodies and draws the noise; the
// control loop is control::FlightMission, the coordinator swarm-formation runs over DDS, and the
// estimates come from control::SwarmEstimator, the class swarm-positioning runs. The leader FY00 flies
// the plan; followers measure bearings to the round's emitters through their attitude jitter and fly
// the velocity commands (or just copy the leader's announced track when correction is off).
// Scored against truth in the leader's true formation frame (x along its track), outside the loop.

#include "swarm/control/flight_mission.hpp"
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
  std::vector<FlightSample> samples;     // one per time step, after it
  std::vector<RoundRecord> rounds;       // one per emission round
  std::vector<LegReport> legs;
  double rms_error_m = 0.0;              // RMS over followers and time
  double settle_threshold_m = 0.0;
  int emissions_total = 0;
  std::map<int, std::vector<Eigen::Vector2d>> tracks;  // true ground positions after each step
};

// Scores a flight from the true poses after each step: the slot error of every scored drone in the
// leader's true track frame. Used offline and by `swarmctl run` on sim/ground_truth.
class FlightScorer {
 public:
  FlightScorer(control::Formation formation, const scenario::FlightPlan& plan);
  // The poses after step `step` was flown (ground frame), the leader's among them.
  void add(int step, const std::map<int, Eigen::Vector3d>& positions, double leader_yaw_rad);
  // Legs and the flight's RMS from the samples so far.
  void finish(FlightResult& out) const;
  [[nodiscard]] const std::vector<FlightSample>& samples() const { return samples_; }
  [[nodiscard]] double threshold_m() const { return threshold_m_; }

 private:
  control::Formation formation_;
  std::vector<control::LegSpan> legs_;
  double dt_;
  double threshold_m_;
  std::vector<FlightSample> samples_;
  std::vector<int> steps_;
  std::map<int, std::vector<Eigen::Vector2d>> tracks_;
};

// `correction` overrides the scenario's controller.correction when given.
FlightResult run_flight_mission(const scenario::Scenario& s, const MissionOverrides& overrides = {},
                                std::optional<bool> correction = std::nullopt);

}  // namespace swarm::sim
