#pragma once
// swarm-drone: one DomainParticipant for the drones this process hosts (one, as on a real airframe,
// or several simulated ones). Per round, each hosted drone that the schedule names either emits
// (announces its signal and, simulated, publishes its true pose as the signal) or listens (measures
// the round's signals and publishes a BearingMeasurement); it flies every motion command it gets.

#include "simulated_drone.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <vector>

namespace swarm::drone {

struct DroneAgentOptions {
  int domain = 0;
  std::vector<int> ids;
  std::uint64_t seed = 0;
  bool anonymous = false;     // announce signals without the emitter number
  bool type_information = false;
  std::chrono::milliseconds listen_timeout{1000};   // wait this long for a round's signals
  std::chrono::milliseconds command_timeout{2000};  // ... and for the previous round's command
};

class DroneAgent {
 public:
  DroneAgent(const scenario::Scenario& scenario, DroneAgentOptions options);
  ~DroneAgent();
  // Serves until stop(); returns the process exit code.
  int run();
  void stop() { loop_.stop(); }

 private:
  struct Hosted {
    int id = 0;
    std::unique_ptr<SimulatedDrone> drone;
    int last_participated = 0;   // the last round it emitted or measured in
    int last_commanded = 0;      // the last round whose command it flew
    std::optional<msg::EmitterSchedule> pending;  // a schedule waiting for its turn
    dds::EventLoop::Clock::time_point pending_since;
  };

  void on_schedule(const msg::EmitterSchedule& s);
  void on_command(const msg::MotionCommand& c);
  void on_ground_truth(const msg::GroundTruth& g);
  void advance(Hosted& h);              // acts on a pending schedule when its time has come
  void emit(Hosted& h, const msg::EmitterSchedule& s);
  void listen(Hosted& h, const msg::EmitterSchedule& s);
  void publish_pose(const Hosted& h, int round, bool emitting, std::uint32_t signal);
  void muster();                        // until round 1: tell positioning this drone can be heard
  std::uint32_t signal_of(int drone, int round) const;

  DroneAgentOptions options_;
  std::shared_ptr<SignalField> field_ = std::make_shared<SignalField>();
  std::map<int, Hosted> hosted_;
  // Signals of each round in schedule order: sim/ground_truth tells which emitter sent which.
  std::map<int, std::map<int, std::uint32_t>> signals_by_emitter_;
  dds::EventLoop loop_;
  std::unique_ptr<dds::Participant> participant_;
  std::optional<dds::Participant::Writer<msg::EmitterAnnouncement>> announcements_;
  std::optional<dds::Participant::Writer<msg::BearingMeasurement>> measurements_;
  std::optional<dds::Participant::Writer<msg::GroundTruth>> truth_;
  long measurements_sent_ = 0, emissions_ = 0, commands_flown_ = 0;
  bool started_ = false;  // a schedule of round 1 or later has arrived: the muster is over
};

}  // namespace swarm::drone
