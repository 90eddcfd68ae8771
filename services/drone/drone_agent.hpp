#pragma once
// swarm-drone: the agent of the drones this process hosts (one, as on a real airframe, or several
// simulated ones), on one DomainParticipant. It talks to each drone only through its BearingSource
// and Airframe (hardware.hpp). Per round, each hosted drone that the schedule names either emits
// (switches its transmitter on and announces the signal; the leader of a flying mission adds its
// track) or listens (measures the round's signals and publishes a BearingMeasurement).
//   adjusting: it flies every displacement command it gets;
//   flying:    it flies one control step per command (the mission clock) and reports its IMU after it.

#include "drone_state.hpp"
#include "hardware.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"

#include <chrono>
#include <functional>
#include <memory>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace swarm::drone {

struct DroneAgentOptions {
  int domain = 0;
  std::vector<int> ids;
  bool type_information = false;
  std::uint64_t seed = 0;     // of the signal ids
  bool anonymous = false;     // announce signals without the emitter number
  bool flying = false;        // the mission has a flight plan: steps, velocity commands, IMU
  int flight_steps = 0;       // flying: the plan's control steps (a command beyond them is not for this flight)
  bool keeps_station = false;  // the mission keeps station (stop.keep_station_rounds): silent periods' holds
  std::chrono::milliseconds listen_timeout{1000};   // wait this long for a round's signals
  std::chrono::milliseconds command_timeout{2000};  // ... and for the previous round's command
  std::string state_file;     // resume from it when it exists, write it after every change ("": none)
  // The link watchdog: scheduled by a formation, with a positioning participant discovered, while
  // no reader has matched this process's measurements for this long, the agent ends with
  // kNewParticipant and swarm-drone starts it again on a new participant, which every peer
  // discovers and authenticates anew. It mends the stuck pair of Fast DDS 2.9.1's SecurityManager
  // race (docs/operations.md "Faults"); 0 turns it off.
  std::chrono::milliseconds unmatched_timeout{4000};
};

class DroneAgent {
 public:
  // `make_hardware` gets the agent's participant and a callback for "a signal reached a sensor".
  using HardwareFactory = std::function<std::unique_ptr<DroneHardware>(dds::Participant&, std::function<void()> signal_arrived)>;
  // `handed_over`: the state of the agent this one replaces in the same process (run() returned
  // kNewParticipant); without it, the state file's.
  DroneAgent(DroneAgentOptions options, const HardwareFactory& make_hardware, std::optional<DroneState> handed_over = std::nullopt);
  ~DroneAgent();
  // A signal reached a hosted sensor: a listener waiting for it may measure now (any thread).
  void signal_arrived() { loop_.post([this] { advance_all(); }); }
  // What run() returns when the link watchdog fired: start again on a new participant.
  static constexpr int kNewParticipant = 75;
  // Serves until stop(); returns the process exit code, or kNewParticipant.
  int run();
  // Every hosted drone's state, as the state file has it (what a replacing agent resumes from).
  [[nodiscard]] DroneState snapshot() const;
  void stop() { loop_.stop(); }

 private:
  struct Hosted {
    HostedDrone hw;
    int last_participated = 0;   // the last round it emitted or measured in
    int last_commanded = 0;      // adjusting: the last round whose command it flew
    int last_held = 0;           // keeping station: the last silent period it held through
    int next_step = 0;           // flying: the control step it flies next
    Imu imu;                     // flying: its reading at the start of next_step
    std::optional<msg::EmitterSchedule> pending;  // a schedule waiting for its turn
    dds::EventLoop::Clock::time_point pending_since;
  };

  void on_schedule(const msg::EmitterSchedule& s);
  void on_command(const msg::MotionCommand& c);
  void advance_all();
  void advance(Hosted& h, bool now = false);  // acts on a pending schedule when its time has come (or now)
  void emit(Hosted& h, const msg::EmitterSchedule& s);
  void listen(Hosted& h, const msg::EmitterSchedule& s);
  void fly_step(Hosted& h, const msg::MotionCommand& c);
  void publish_imu(const Hosted& h);
  void muster();  // until round 1: tell positioning this drone can be heard
  bool link_stuck();  // the link watchdog (DroneAgentOptions::unmatched_timeout)
  std::optional<DroneState> load_state();    // the state file, when there is one and it is sound
  void resume(const DroneState& state, const char* source);  // source: what the log says it came from
  // Runs `action` once the state that says it happened is in the state file. Adjusting, the saves
  // of a burst of samples (a round's commands for a hundred hosted drones) become one: actions wait
  // in order until the loop is idle, then one save, the actions, and one save of what they changed
  // (three whole-file saves per drone per round would be most of a 100-drone process's CPU:
  // docs/results/2026-12-18-scaling-1000.md). Flying, at once: a step's measurement is taken where
  // the drone is before the step.
  void after_saving(std::function<void()> action);
  void flush();                              // the coalesced save, then the actions waiting for it
  void save();                               // to the state file, when there is one
  std::uint32_t signal_of(int drone, int round) const;

  DroneAgentOptions options_;
  std::string ids_text_;  // options_.ids as ranges ("0-99"): the participant's name, user data and logs
  std::map<int, Hosted> hosted_;
  dds::EventLoop loop_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<DroneHardware> hardware_;
  std::optional<dds::Participant::Writer<msg::EmitterAnnouncement>> announcements_;
  std::optional<dds::Participant::Writer<msg::BearingMeasurement>> measurements_;
  std::optional<dds::Participant::Writer<msg::ImuState>> imu_;
  long measurements_sent_ = 0, emissions_ = 0, commands_flown_ = 0, steps_flown_ = 0, state_write_failures_ = 0;
  bool started_ = false;  // a schedule of round 1 or later has arrived: the muster is over
  bool scheduled_ = false;  // a schedule (the muster's too) has arrived: a formation runs a mission
  // Since when no reader has matched the measurements while scheduled (the link watchdog), and the
  // positioning participants discovered (by GUID).
  std::optional<dds::EventLoop::Clock::time_point> unmatched_since_;
  std::set<std::string> positioning_peers_;
  bool state_changed_ = false;                  // not saved since
  std::vector<std::function<void()>> actions_;  // waiting for the save (adjusting)
};

}  // namespace swarm::drone
