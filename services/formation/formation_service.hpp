#pragma once
// swarm-formation: runs the adjustment mission of a scenario over DDS.
//
//   wait for the drones (discovery: participants whose user data names their drone ids)
//   each round: libcontrol schedules the emitters → EmitterSchedule (with the beliefs positioning needs)
//               → wait for one PositionEstimate per participant (or the round timeout)
//               → AdjustmentController::apply → one MotionCommand per participant (zero = hold)
//               → FormationStatus
//   a drone whose participant lease lapses is marked lost and planned without; a drone that appears
//   late is added; the mission ends when every drone still in the formation is converged.
//
// Never links libsim, never reads sim/ topics.

#include "swarm/control/adjustment.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/scenario/scenario.pb.h"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>

namespace swarm::formation_service {

struct FormationOptions {
  int domain = 0;
  bool type_information = false;
  std::chrono::milliseconds start_timeout{10000};  // start with the drones present by then
  std::chrono::milliseconds join_timeout{30000};   // a drone not seen by then is given up
  std::chrono::milliseconds round_timeout{5000};   // wait this long for a round's estimates
  std::chrono::milliseconds round_period{0};       // minimum time between schedules (pacing)
};

class FormationService {
 public:
  FormationService(const scenario::Scenario& scenario, FormationOptions options);
  ~FormationService();
  // Runs the mission; returns 0 converged, 1 failed (rounds exhausted, references lost), 3 stopped.
  int run();
  void stop() { loop_.stop(); }

 private:
  void on_peer(const dds::PeerEvent& e);
  void on_estimate(const msg::PositionEstimate& e);
  bool wait(dds::EventLoop::Clock::time_point until);  // false when stopped
  bool wait_for_start();
  void apply_membership();
  void publish_schedule(int round, const std::vector<int>& emitters);
  void publish_status(int round, msg::FormationPhase phase, const std::vector<int>& emitters, const control::RoundOutcome* outcome);
  [[nodiscard]] bool references_present() const;

  scenario::Scenario scenario_;
  control::AdjustmentController controller_;
  FormationOptions options_;
  int max_rounds_;

  // Membership, from discovery.
  std::map<std::string, std::vector<int>> drones_by_peer_;  // participant GUID → drones it hosts
  std::set<int> present_, lost_;
  std::set<int> heard_;  // drones positioning answered the muster of (round-0 estimates)
  bool positioning_present_ = false;
  std::set<int> planned_;  // the drones the controller plans with

  // The round being collected.
  int round_ = 0;
  std::set<int> participants_;
  std::map<int, msg::PositionEstimate> estimates_;
  std::map<int, msg::DroneState> last_state_;
  int emissions_total_ = 0;

  dds::EventLoop loop_;
  std::unique_ptr<dds::Participant> participant_;
  std::optional<dds::Participant::Writer<msg::EmitterSchedule>> schedules_;
  std::optional<dds::Participant::Writer<msg::MotionCommand>> commands_;
  std::optional<dds::Participant::Writer<msg::FormationStatus>> status_;
};

}  // namespace swarm::formation_service
