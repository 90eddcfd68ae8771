#pragma once
// The flying mission's control loop (seed §2.3): what to schedule and command at each step.
// control::FlightCoordinator decides when (the steps, the waits, membership, the end) and drives it,
// in swarm-formation over DDS and in libsim's offline flight alike.
//
// Time is counted in control steps of the flight plan's `time_step_s`; every `round_period_s` a step
// is an emission round. At step k:
//   imu(k)           each follower's own IMU (speed, heading), as it reports it after flying k-1
//   plan(k)          on an emission step: the round's emitters (the leader first) and the beliefs
//                    positioning locates with (emitters at their slots, receivers around their estimate)
//   leader_track()   the leader's announcement with its emission: speed, heading, turn rate, and the
//                    speed it is accelerating to; extrapolated between emissions
//   estimates()      the round's fixes, turned into the leader's track frame by the IMU heading
//   step(k)          a velocity command (speed, yaw rate) for every follower: PID of seed
//                    eqs. (22)-(26) around the slot's rigid-motion feedforward, dead reckoning between fixes
// A lost follower is no longer scheduled or commanded. One that joins again (its link back) is
// commanded from its slot prior at once and scheduled once its IMU reports a step under way (its
// agent flies the steps it missed with its first command). Sees measurements and reports only.

#include "swarm/control/flight_controller.hpp"
#include "swarm/control/mission.hpp"
#include "swarm/scenario/scenario.pb.h"

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

namespace swarm::control {

// What the leader announces of its own motion (ground frame heading, counter-clockwise from +x).
struct LeaderTrack {
  int step = 0;                      // the control step it describes (the start of it)
  double speed_mps = 0.0;
  double commanded_speed_mps = 0.0;  // the speed of the plan's leg; reached at accel_mps2
  double accel_mps2 = 0.0;           // the magnitude of its speed change per second until then
  double heading_rad = 0.0;
  double turn_rate_rad_s = 0.0;
  double commanded_turn_rate_rad_s = 0.0;  // the leg's turn rate; reached at turn_accel_rad_s2
  double turn_accel_rad_s2 = 0.0;          // 0: the turn rate changes at once
};

// A follower's own IMU at a step.
struct ImuState {
  double speed_mps = 0.0;
  double heading_rad = 0.0;  // ground frame
};

struct VelocityCommand {
  int drone = 0;
  double speed_mps = 0.0;
  double yaw_rate_rad_s = 0.0;
};

// The flight plan's legs in steps: where each starts, its speed and turn rate.
struct LegSpan {
  int first_step = 0;
  int steps = 0;
  double speed_mps = 0.0;
  double turn_rate_rad_s = 0.0;
};
std::vector<LegSpan> leg_spans(const scenario::FlightPlan& plan);
int plan_steps(const scenario::FlightPlan& plan);  // the control steps of the whole plan
int steps_per_round(const scenario::FlightPlan& plan);

class FlightMission {
 public:
  // `policy`: a registered emitter policy that flies (emitter_policy.hpp), given `policy_config`.
  FlightMission(Formation formation, FlightGains gains, const scenario::FlightPlan& plan, std::string_view policy,
                const PolicyConfig& policy_config);
  // The policy holds on to formation(): the mission stays where it was built.
  FlightMission(const FlightMission&) = delete;
  FlightMission& operator=(const FlightMission&) = delete;

  [[nodiscard]] int steps() const { return steps_; }
  [[nodiscard]] double dt_s() const { return dt_; }
  [[nodiscard]] int steps_per_round() const { return steps_per_round_; }
  [[nodiscard]] bool emission_step(int step) const { return step % steps_per_round_ == 0; }
  [[nodiscard]] int round_of(int step) const { return step / steps_per_round_ + 1; }
  [[nodiscard]] const Formation& formation() const { return formation_; }
  [[nodiscard]] const std::vector<LegSpan>& legs() const { return legs_; }

  void drone_lost(int drone);
  void drone_joined(int drone);
  [[nodiscard]] const std::set<int>& present() const { return present_; }
  // Joined again and not yet heard at a step under way: commanded, not scheduled, not waited for.
  [[nodiscard]] bool catching_up(int drone) const { return catching_up_.count(drone) > 0; }

  void imu(int drone, int step, const ImuState& state);
  // The emission round of `step` (an emission step): emitters and the participants' beliefs.
  RoundPlan plan(int step);
  void leader_track(const LeaderTrack& track);
  // The round's estimates (positioning's reports, one per participant); returns the fixes taken.
  int estimates(int round, const std::vector<EstimateReport>& reports);
  // The commands of step `step`, for every present follower.
  std::vector<VelocityCommand> step(int step);

  [[nodiscard]] std::optional<positioning::Vec2> estimate(int drone) const { return controller_.estimate(drone); }
  // The heading follower `drone` is steered on (its IMU's, smoothed by heading_smoothing).
  [[nodiscard]] std::optional<double> steering_heading(int drone) const {
    const auto it = imu_.find(drone);
    return it == imu_.end() ? std::nullopt : std::optional<double>(it->second.heading_rad);
  }
  [[nodiscard]] int emissions_total() const { return emissions_total_; }
  // The leader's track extrapolated to the start of `step`, as its airframe flies it.
  [[nodiscard]] LeaderTrack track_at(int step) const;
  [[nodiscard]] bool correction() const { return gains_.correction; }

 private:
  [[nodiscard]] FlightState state_at(int drone, const LeaderTrack& track) const;
  // Dead reckoning of every follower up to the start of `step` (once per step).
  void propagate_to(int step);

  Formation formation_;
  FlightGains gains_;
  FlightController controller_;
  std::unique_ptr<EmitterPolicy> policy_;
  double dt_;
  int steps_per_round_;
  int steps_;
  std::vector<LegSpan> legs_;
  int leader_;
  std::set<int> present_;
  std::set<int> catching_up_;
  std::map<int, ImuState> imu_;           // the latest IMU reading of each follower (heading smoothed)
  std::map<int, double> yaw_commanded_;   // the yaw rate each follower was last commanded
  std::map<int, std::map<int, double>> round_heading_;  // round → follower → IMU heading at its measurement
  std::map<int, std::vector<std::pair<int, positioning::Vec2>>> round_emitters_;  // round → emitters at the positions planned with
  std::optional<LeaderTrack> track_;
  int propagated_ = 0;  // dead reckoning is done up to the start of this step
  int emissions_total_ = 0;
};

}  // namespace swarm::control
