#pragma once
// swarm-formation on a flying scenario: the control loop of control::FlightMission (the coordinator
// `swarmctl simulate` runs) over DDS, on one mission clock that it keeps:
//
//   step k (mission time k·time_step_s; at most time_scale times faster than real time):
//     wait for every present drone's ImuState of step k (the state after flying k-1)
//     an emission step: EmitterSchedule (round, step, beliefs) → wait for the leader's announcement
//       (its track) and positioning's PositionEstimates → FlightMission::estimates → FormationStatus
//     FlightMission::step → a MotionCommand per drone: COMMAND_VELOCITY (followers), COMMAND_FLIGHT_PLAN
//       (the leader): the drones fly step k on it
//   a drone whose participant lease lapses is marked lost and no longer waited for; discovered
//   again (its link back), it is taken back: commanded from its slot prior until its next fix
//   (FlightController::drone_joined), scheduled and waited for once it reports a step under way.
// Never links libsim, never reads sim/ topics.

#include "drones_by_peer.hpp"
#include "swarm/control/flight_mission.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/scenario/scenario.pb.h"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

namespace swarm::formation_service {

struct FlightOptions {
  int domain = 0;
  bool type_information = false;
  double time_scale = 1.0;                         // mission time per real time
  std::chrono::milliseconds start_timeout{10000};  // start with the drones present by then
  std::chrono::milliseconds step_timeout{1000};    // wait this long for a step's IMU states
  std::chrono::milliseconds round_timeout{3000};   // ... and for a round's estimates
};

// Control-loop latency, measured per emission step: the round's last estimate in → the step's
// velocity commands out (what bench/dds_control_latency reports).
struct LoopTimes {
  std::vector<double> estimate_to_command_ms;
  std::vector<double> step_ms;  // IMU states of a step all in → its commands out
};

class FlightService {
 public:
  FlightService(const scenario::Scenario& scenario, FlightOptions options);
  ~FlightService();
  // Flies the plan; 0 completed, 1 failed (the leader lost, never started), 3 stopped.
  int run();
  void stop() { loop_.stop(); }

 private:
  void on_peer(const dds::PeerEvent& e);
  bool start();
  bool wait(const std::function<bool()>& done, std::chrono::milliseconds timeout);
  // Whether a step waits for drone `id`'s state: flown by the mission and on its clock.
  [[nodiscard]] bool awaited(int id) const;
  // Every awaited drone's state at the start of `step` is in.
  bool states_in(int step);
  void publish_status(int round, msg::FormationPhase phase, const std::vector<int>& emitters);
  void publish_commands(int step, const std::vector<control::VelocityCommand>& commands);

  control::FlightMission mission_;
  FlightOptions options_;
  int leader_;
  DronesByPeer drones_by_peer_;
  std::set<int> present_, lost_, heard_;
  std::set<int> back_;   // every drone taken back during the flight (the completion line)
  bool flying_ = false;  // start() is over: a drone discovered now comes back from a loss
  bool positioning_ = false;
  int step_ = 0;  // the step being flown
  std::map<int, std::map<int, control::ImuState>> imu_;  // step → drone → state
  std::map<int, control::LeaderTrack> tracks_;           // round → the leader's announced track
  int round_ = 0;
  std::map<int, control::EstimateReport> estimates_;     // this round's
  std::set<int> participants_;
  LoopTimes times_;
  long late_steps_ = 0;

  dds::EventLoop loop_;
  std::unique_ptr<dds::Participant> participant_;
  std::optional<dds::Participant::Writer<msg::EmitterSchedule>> schedules_;
  std::optional<dds::Participant::Writer<msg::MotionCommands>> commands_;
  std::optional<dds::Participant::Writer<msg::FormationStatus>> status_;
};

}  // namespace swarm::formation_service
