#pragma once
// The adjustment mission's coordinator: the one place that decides when a round is scheduled, when
// it is complete, who takes part, what phase the mission is in and when it ends. Both drivers run it:
// swarm-formation (events from DDS: discovery, estimates; actions become samples) and libsim's
// offline mission (events from the simulator, on a virtual clock). "Offline equals DDS" holds because
// there is only this one copy of the logic.
//
//   starting ── drones, positioning, links ready ──▶ mustering ── muster acknowledged, every drone
//   heard ──▶ scheduling ──▶ collecting ── every participant's estimate, or the round timeout ──▶
//   (report) ──▶ scheduling … until converged (with every drone present), failed (references lost,
//   max rounds) or, converged while drones are absent, holding: silent until they join or the join
//   timeout passes. With keep_station_rounds, converged goes on to keeping station: a silent round
//   period at a time (quiet) while every drone's predicted error, grown by the drift, stays below
//   quiet_below_m, a round (scheduling) when it would not, until that many periods have passed.
//
// The coordinator never waits itself: next(now) says what to do and until when nothing will change;
// the driver sleeps until then or until an event arrives (changed() says one did).

#include "swarm/control/adjustment.hpp"

#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace swarm::control {

using MissionTime = std::chrono::steady_clock::time_point;

// The timeouts of both coordinators (Mission, FlightCoordinator), declared once: swarm-formation's
// options fill them in. A flight's rounds come every round_period_s, so its round timeout defaults
// to kFlightRoundTimeout instead.
struct MissionTiming {
  std::chrono::milliseconds start_timeout{10000};  // start with the drones present by then
  std::chrono::milliseconds join_timeout{30000};   // adjusting: a drone not seen by then is given up
  std::chrono::milliseconds round_timeout{5000};   // wait this long for a round's estimates
  std::chrono::milliseconds round_period{0};       // adjusting: minimum time between schedules (pacing)
  std::chrono::milliseconds muster_timeout{3000};  // start round 1 anyway after this
  std::chrono::milliseconds muster_settle{100};    // after the muster, before round 1
  std::chrono::milliseconds step_timeout{1000};    // flying: wait this long for a step's IMU states
  double time_scale = 1.0;                         // flying: mission time per real time; 0: unpaced
};
inline constexpr std::chrono::milliseconds kFlightRoundTimeout{3000};

// keeping_station: converged, watched until stop.keep_station_rounds have passed (converged after).
enum class MissionPhase { waiting_for_drones, adjusting, converged, failed, keeping_station };
enum class MemberState { ok, unlocated, lost, absent };

// What positioning said about one participant of a round.
struct EstimateReport {
  enum class Kind { fix, reference, failed };
  int drone = 0;
  int round = 0;
  Kind kind = Kind::failed;
  DroneFix fix;      // kind == fix
  std::string code;  // kind == failed: why (a libpositioning error code, or no_measurement)
  int outliers = 0;  // this drone's measurements gated out as gross errors this round
};

// One report per participant, as positioning publishes them: fixes, references (trusted drones),
// and for everyone else the reason the round gave no fix.
std::vector<EstimateReport> reports_for(const RoundEstimates& estimates, const SwarmBelief& participants);

struct RoundPlan {
  int round = 0;                // 0: the muster
  std::vector<int> emitters;    // origin drone first
  SwarmBelief participants;     // every drone the round counts on, with the beliefs positioning needs
};

struct RoundReport {
  int round = 0;
  std::vector<int> emitters;
  MissionPhase phase = MissionPhase::adjusting;
  std::map<int, positioning::Vec2> commands;  // every participant (zero = hold)
  RoundOutcome outcome;
  std::map<int, MemberState> states;          // every drone of the formation
  int estimates_received = 0;
  int participants = 0;
  int unlocated = 0;                          // participants without a usable fix
  int emissions_total = 0;
  int lost = 0;
  int absent = 0;
  double latency_ms = 0.0;                    // the round's start (before the emitter policy) → last estimate
  double plan_ms = 0.0;                       // of it, the emitter policy's time (wall clock)
};

// What a restarted formation needs to continue a mission where it stopped (swarm-formation writes
// it to its state file before every schedule and after every report): the last round number, the
// beliefs of the planned drones, the emissions spent, who was lost and whether it had converged.
struct MissionState {
  int round = 0;
  int emissions_total = 0;
  SwarmBelief beliefs;  // the planned drones
  std::set<int> lost;
  bool converged = false;
  int station_until = 0;  // keeping station up to this round period (0: not yet)
  int max_rounds = 0;     // the round budget as the watch raised it (0: the scenario's)
  bool reported = false;  // round's commands went out (false: saved at its schedule)
};

// Why the mission finished, or a condition worth logging on the way (none: nothing to say).
enum class MissionReason {
  none,
  start_failed,     // finished: the drones, positioning or the links were not ready by the timeouts
  muster_timeout,   // wait: some readers did not acknowledge the muster; starting anyway
  keeping_station,  // report: converged, now silent while every predicted error stays below target
  holding,          // report: converged; waiting for absent drones before the next round
  converged,        // finished
  references_lost,  // finished: the frame's references are gone
  max_rounds,       // finished: the round budget is spent
  join_timeout,     // finished: converged, absent drones given up
  station_kept,     // finished: the station-keeping watch is over
  done,             // finished: next() after the end
};
// The reason's name in logs and tests ("start_failed", ...).
const char* reason_name(MissionReason reason);
// The log line's text: the name, with what it means for the conditions that are not an end.
std::string reason_text(MissionReason reason);

class Mission {
 public:
  enum class Do {
    wait,       // nothing to do until `until` (or an event)
    muster,     // publish the round-0 plan
    schedule,   // publish `plan`
    report,     // deliver `report` (commands, status); more follows
    quiet,      // station keeping: round period `report->round` passes in silence (no schedule, no
                // emission); deliver `report` (every drone's hold, the status)
    finished,   // the mission is over: `exit_code`, `report` when the end came with one
  };
  struct Action {
    Do what = Do::wait;
    MissionTime until{};
    RoundPlan plan;
    std::optional<RoundReport> report;
    int exit_code = 0;                           // finished: 0 converged, 1 failed
    MissionReason reason = MissionReason::none;  // finished, or a condition worth logging
    std::vector<int> unheard;                    // muster timed out without these drones' answers
  };

  Mission(Formation formation, AdjustmentConfig config, int max_rounds, MissionTiming timing);

  // Events. Each returns whether it was taken (false: stale, unknown or not asked for).
  bool drone_joined(int drone);
  bool drone_lost(int drone);
  void positioning_present(bool present);
  // The mission starts only once an observer is present (the scorer of `swarmctl run`, which would
  // otherwise miss a mission that ends before it is discovered), or at the start timeout.
  void require_observer() { observer_required_ = true; }
  void observer_present(bool present);
  void links_ready(bool ready);               // the driver's transport can reach every peer
  void muster_acknowledged(bool acknowledged);
  bool muster_answered(int drone);
  bool estimate(const EstimateReport& report);

  // Resuming: only before round 1 is scheduled. The mission continues at state.round + 1 and plans
  // each drone of state.beliefs with its saved belief when it is seen again; its muster waits for
  // the acknowledgement only (the drones mustered for the earlier instance and do not answer again).
  // False (nothing changed) otherwise.
  bool resume(const MissionState& state);
  [[nodiscard]] MissionState snapshot() const;

  // What to do at `now`. Call again after acting on anything but `wait` and `finished`.
  Action next(MissionTime now);
  // An event since the last next() may let the mission progress.
  [[nodiscard]] bool changed() const { return changed_; }
  // Drones that joined the plan after round 1 was scheduled, since the last call (they are planned
  // with from the next round on).
  std::vector<int> take_added();

  [[nodiscard]] const AdjustmentController& controller() const { return controller_; }
  [[nodiscard]] const Formation& formation() const { return controller_.formation(); }
  [[nodiscard]] int round() const { return round_; }
  [[nodiscard]] int max_rounds() const { return max_rounds_; }
  [[nodiscard]] MissionPhase phase() const;
  [[nodiscard]] std::map<int, MemberState> states() const;
  [[nodiscard]] int emissions_total() const { return emissions_total_; }
  [[nodiscard]] const std::set<int>& present() const { return present_; }
  [[nodiscard]] const std::set<int>& lost() const { return lost_; }
  [[nodiscard]] bool references_present() const;

 private:
  enum class Stage { starting, mustering, settling, scheduling, collecting, holding, keeping_station, done };
  void apply_membership();
  [[nodiscard]] int absent() const;
  RoundReport finish_round(MissionTime now);
  static Action wait_until(MissionTime t) { return {.what = Do::wait, .until = t}; }
  static Action finish(int exit_code, MissionReason reason, std::optional<RoundReport> report = std::nullopt) {
    return {.what = Do::finished, .report = std::move(report), .exit_code = exit_code, .reason = reason};
  }

  AdjustmentController controller_;
  MissionTiming timing_;
  int max_rounds_;

  Stage stage_ = Stage::starting;
  std::optional<MissionTime> started_;
  MissionTime deadline_{};       // of the current stage
  MissionTime join_deadline_{};
  std::optional<MissionTime> references_deadline_;  // scheduling waits for absent references until then
  std::optional<int> station_until_;  // keeping station up to this round period (set at the first convergence)
  MissionTime round_start_{};
  MissionTime scheduled_at_{};
  double plan_ms_ = 0.0;  // the current round's emitter policy, measured on the steady clock
  MissionTime last_estimate_at_{};
  bool changed_ = true;
  bool converged_ = false;  // after the last round, with the drones planned for the next

  std::set<int> present_, lost_, heard_, planned_;
  bool positioning_ = false, links_ = false, acknowledged_ = false;
  bool observer_required_ = false, observer_ = false;

  int round_ = 0;
  std::vector<int> emitters_;
  std::set<int> participants_;
  std::map<int, EstimateReport> estimates_;
  std::map<int, MemberState> round_states_;  // participants' states after the last round
  int emissions_total_ = 0;
  std::optional<RoundReport> last_report_;
  std::vector<int> added_;
  bool resuming_ = false;
  SwarmBelief resumed_;  // saved beliefs, taken by apply_membership as each drone is seen
};

}  // namespace swarm::control
