#pragma once
// The flying mission's coordinator: the one place that decides when a flight starts, when a control
// step may be flown, who is waited for, when a round is complete and when the flight ends. Both
// drivers run it: swarm-formation (events from DDS: discovery, IMU states, the leader's track,
// estimates; actions become samples) and libsim's offline flight (events from the simulator, on a
// virtual clock), so the two fly the same mission by construction (control::Mission is its
// adjusting counterpart). What to command is control::FlightMission's, which it drives.
//
//   starting ── positioning, links and every drone (or, at the start timeout, the leader) ──▶
//   mustering ── muster acknowledged, every present drone heard (or the muster timeout) ──▶ settling
//   ──▶ step k: paced (no earlier than k steps of mission time after the first, at time_scale) ──▶
//   states: every awaited drone's IMU state of step k (or the step timeout: imu_late) ──▶
//     an emission step: schedule ──▶ collecting: the leader's track of the round and an estimate
//     per participant (or the round timeout: round_late) ──▶ command
//     any other step: command
//   ──▶ step k + 1 … after the last step, every awaited drone's state after it (or the step
//   timeout) ──▶ finished (completed). The leader lost at a step: finished (failed).
// A drone absent when the flight starts is flown without; one lost mid-flight is no longer waited
// for, scheduled or commanded; one that comes back is commanded from its slot prior at once and
// waited for (and scheduled) once it reports a step under way (FlightMission::drone_joined).
//
// The coordinator never waits itself: next(now) says what to do and until when nothing will change.

#include "swarm/control/flight_mission.hpp"
#include "swarm/control/mission.hpp"

#include <map>
#include <optional>
#include <set>
#include <vector>

namespace swarm::control {

enum class FlightReason {
  none,
  start_failed,  // finished: positioning, the links or the leader were not there by the timeouts
  leader_lost,   // finished: the leader's participant is gone; nobody can follow it
  completed,     // finished: every step of the plan flown
};
const char* reason_name(FlightReason reason);

// One emission round as the coordinator saw it complete.
struct FlightRound {
  int round = 0;
  int step = 0;
  std::vector<int> emitters;
  int estimates = 0;     // received, of
  int participants = 0;  // asked for
  bool track = false;    // the leader's announcement of the round arrived
  bool late = false;     // the round timeout passed first
  int fixes = 0;         // taken by the filter
  MissionTime scheduled_at{};
  MissionTime complete_at{};  // the last estimate in, or the timeout
};

class FlightCoordinator {
 public:
  enum class Do {
    wait,      // nothing to do until `until` (or an event)
    muster,    // publish the round-0 plan
    schedule,  // publish `plan` (the round of step `step`)
    command,   // publish `commands` for step `step`; `round` when it was an emission step
    finished,  // the flight is over: `exit_code`, `reason`
  };
  struct Action {
    Do what = Do::wait;
    MissionTime until{};
    int step = 0;
    RoundPlan plan;
    std::vector<VelocityCommand> commands;
    std::optional<FlightRound> round;
    MissionTime states_at{};     // command: when the step's states were all in (or timed out)
    std::vector<int> imu_late;   // schedule/command: the step's states timed out without these drones'
    std::vector<int> unheard;    // the first step: the muster timed out without these drones' answers
    bool muster_timeout = false; // the first step: the muster was not acknowledged in time
    int exit_code = 0;           // finished: 0 completed, 1 failed
    FlightReason reason = FlightReason::none;
  };

  // timing: start_timeout (flown with the drones present then; start_failed at twice it),
  // step_timeout, round_timeout, muster_timeout, muster_settle and time_scale (0: no pacing).
  FlightCoordinator(FlightMission& mission, MissionTiming timing);

  // Events. Each returns whether it was taken (false: stale, unknown or not asked for).
  bool drone_joined(int drone);
  bool drone_lost(int drone);
  void positioning_present(bool present);
  void links_ready(bool ready);
  void muster_acknowledged(bool acknowledged);
  bool muster_answered(int drone);
  // Drone `drone`'s IMU state at the start of `step` (after flying step - 1); the leader's too (it
  // shows the leader flew), though only the followers' steer.
  bool imu(int drone, int step, const ImuState& state);
  // The leader's track announced with round `round`'s emission: it must describe that round's step.
  bool leader_track(int round, const LeaderTrack& track);
  bool estimate(const EstimateReport& report);

  Action next(MissionTime now);
  [[nodiscard]] bool changed() const { return changed_; }

  [[nodiscard]] const FlightMission& mission() const { return mission_; }
  // Past the start: a drone discovered now comes back from a loss.
  [[nodiscard]] bool flying() const { return stage_ != Stage::starting; }
  // Still waiting on the links and the muster's acknowledgement (links_ready, muster_acknowledged).
  [[nodiscard]] bool starting() const { return stage_ == Stage::starting || stage_ == Stage::mustering; }
  [[nodiscard]] bool has_positioning() const { return positioning_; }
  [[nodiscard]] int step() const { return step_; }
  [[nodiscard]] int round() const { return current_.round; }
  [[nodiscard]] const std::vector<int>& emitters() const { return current_.emitters; }
  [[nodiscard]] const std::set<int>& present() const { return present_; }
  [[nodiscard]] const std::set<int>& lost() const { return lost_; }
  // Every drone taken back during the flight, and the drones absent when it started.
  [[nodiscard]] const std::set<int>& back() const { return back_; }
  [[nodiscard]] const std::vector<int>& absent_at_start() const { return absent_at_start_; }
  [[nodiscard]] long late_steps() const { return late_steps_; }
  // Every drone of the formation: lost, absent, unlocated (no estimate yet, or back and not yet on the
  // mission clock) or ok.
  [[nodiscard]] std::map<int, MemberState> states() const;

 private:
  enum class Stage { starting, mustering, settling, pacing, states, collecting, ending, done };
  // Whether a step waits for drone `id`'s state: flown by the mission and on its clock.
  [[nodiscard]] bool awaited(int id) const;
  [[nodiscard]] bool states_in(int step) const;
  [[nodiscard]] std::vector<int> late(int step) const;
  Action command(MissionTime now, std::optional<FlightRound> round);
  Action finish(int exit_code, FlightReason reason);
  static Action wait_until(MissionTime t) { return {.what = Do::wait, .until = t}; }

  FlightMission& mission_;
  MissionTiming timing_;
  int leader_;
  Stage stage_ = Stage::starting;
  std::optional<MissionTime> started_;
  MissionTime deadline_{};
  MissionTime t0_{};  // the start of step 0: the mission clock's origin
  bool changed_ = true;
  int end_code_ = 0;
  FlightReason end_ = FlightReason::none;

  std::set<int> present_, lost_, heard_, back_;
  std::vector<int> absent_at_start_;
  bool positioning_ = false, links_ = false, acknowledged_ = false;
  bool muster_late_ = false;
  std::vector<int> unheard_;

  int step_ = 0;
  MissionTime states_at_{};
  std::vector<int> imu_late_;
  long late_steps_ = 0;
  std::map<int, std::map<int, ImuState>> imu_;  // step → drone → state
  std::map<int, LeaderTrack> tracks_;           // round → the leader's announced track
  std::set<int> participants_;
  std::map<int, EstimateReport> estimates_;     // this round's
  FlightRound current_;  // the round last scheduled (round 0 before the first)
};

}  // namespace swarm::control
