#pragma once
// swarm-formation: runs a scenario's mission over DDS. The mission's logic (rounds, membership,
// phases, timeouts, convergence) is control::Mission, the same coordinator `swarmctl simulate` runs;
// this service only translates between it and the topics:
//
//   discovery (participants whose user data names their drone ids) → Mission::drone_joined / lost
//   Mission "schedule"  → EmitterSchedule (with the beliefs positioning needs)
//   PositionEstimates   → Mission::estimate (each entry)
//   Mission "report"    → one MotionCommands sample (an entry per participant, zero = hold), FormationStatus
//
// Never links libsim, never reads sim/ topics.

#include "drones_by_peer.hpp"
#include "swarm/control/mission.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/scenario/scenario.pb.h"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace swarm::formation_service {

struct FormationOptions {
  int domain = 0;
  bool type_information = false;
  control::MissionTiming timing;                   // start, join and round timeouts, round period
  std::string state_file;                          // written every round; read at start to resume
  std::string await_peer;                          // start once a participant with this user data is seen ("": none)
};

class FormationService {
 public:
  FormationService(const scenario::Mission& mission, FormationOptions options);
  ~FormationService();
  // Runs the mission; returns 0 converged, 1 failed (rounds exhausted, references lost), 3 stopped.
  int run();
  void stop() { loop_.stop(); }

 private:
  void on_peer(const dds::PeerEvent& e);
  void on_estimate(const msg::PositionEstimate& e);
  [[nodiscard]] bool links_ready() const;
  std::int64_t publish_plan(const control::RoundPlan& plan);  // the schedule's stamp
  void publish_report(const control::RoundReport& report);
  void publish_status(int round, msg::FormationPhase phase, const std::vector<int>& emitters, const control::RoundReport* report);
  // Resuming: from the state file, else from positioning's estimate history (a mission under way).
  void resume_from_state_file();
  void on_history(const msg::PositionEstimate& e);
  void on_muster_answer(const msg::PositionEstimates& answer);
  void resume_from_history();
  void save_state();
  void publish_holds(const control::RoundPlan& plan);
  void publish_commands(int round, const std::map<int, positioning::Vec2>& displacements);

  control::Mission mission_;
  bool observer_peer_ = false;  // the --await-peer participant is discovered
  FormationOptions options_;
  bool mustering_ = false;  // the round-0 plan is out and round 1 is not: watch its acknowledgement
  bool resumed_ = false;
  long state_file_errors_ = 0;
  std::vector<int> hold_rounds_;  // resumed: rounds whose commands may never have gone out
  int history_round_ = 0;    // newest round in the estimate and announcement history (resume_from_history)
  int estimated_round_ = 0;  // newest round in positioning's estimate history
  std::int64_t muster_stamp_ns_ = 0;  // this instance's muster schedule
  // Positioning answered this instance's muster: its estimate history, delivered in order before the
  // answer, is all in (swarm.idl, PositionEstimates).
  bool muster_answered_ = false;
  std::set<int> muster_answers_;  // drones positioning answered, not yet counted (run())
  std::map<int, std::pair<int, control::DroneFix>> history_fixes_;  // drone → (round, newest fix)

  // Membership, from discovery: participant GUID → drones it hosts.
  DronesByPeer drones_by_peer_;

  dds::EventLoop loop_;
  std::unique_ptr<dds::Participant> participant_;
  std::optional<dds::Participant::Writer<msg::EmitterSchedule>> schedules_;
  std::optional<dds::Participant::Writer<msg::MotionCommands>> commands_;
  std::optional<dds::Participant::Writer<msg::FormationStatus>> status_;
};

}  // namespace swarm::formation_service
