#pragma once
// swarm-formation on a flying scenario: a driver of control::FlightCoordinator (the coordinator
// `swarmctl simulate` runs offline) over DDS. Events from DDS (discovery, ImuState, the leader's
// EmitterAnnouncement track, PositionEstimates) go to the coordinator; its actions become samples:
//
//   muster     EmitterSchedule round 0
//   schedule   EmitterSchedule (round, step, beliefs)
//   command    MotionCommands: COMMAND_VELOCITY (followers), COMMAND_FLIGHT_PLAN (the leader): the
//              drones fly step k on it; after an emission step, FormationStatus
//   finished   FormationStatus (completed or failed)
// Never links libsim, never reads sim/ topics.

#include "drones_by_peer.hpp"
#include "swarm/control/flight_coordinator.hpp"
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

using Clock = dds::EventLoop::Clock;

struct FlightOptions {
  int domain = 0;
  bool type_information = false;
  // start_timeout, step_timeout, round_timeout, muster_timeout, muster_settle, time_scale.
  control::MissionTiming timing{.round_timeout = control::kFlightRoundTimeout};
};

// Control-loop latency, measured per emission step: the round's last estimate in → the step's
// velocity commands out (what bench/dds_control_latency reports).
struct LoopTimes {
  std::vector<double> estimate_to_command_ms;
  std::vector<double> step_ms;  // IMU states of a step all in → its commands out
};

class FlightService {
 public:
  FlightService(const scenario::Mission& mission, FlightOptions options);
  ~FlightService();
  // Flies the plan; 0 completed, 1 failed (the leader lost, never started), 3 stopped.
  int run();
  void stop() { loop_.stop(); }

 private:
  void on_peer(const dds::PeerEvent& e);
  void publish_schedule(int step, const control::RoundPlan& plan);
  void publish_status(msg::FormationPhase phase);
  void publish_commands(int step, const std::vector<control::VelocityCommand>& commands);
  void log_completed(Clock::time_point t0) const;

  control::FlightMission mission_;
  control::FlightCoordinator coordinator_;
  FlightOptions options_;
  int leader_;
  DronesByPeer drones_by_peer_;
  LoopTimes times_;

  dds::EventLoop loop_;
  std::unique_ptr<dds::Participant> participant_;
  std::optional<dds::Participant::Writer<msg::EmitterSchedule>> schedules_;
  std::optional<dds::Participant::Writer<msg::MotionCommands>> commands_;
  std::optional<dds::Participant::Writer<msg::FormationStatus>> status_;
};

}  // namespace swarm::formation_service
