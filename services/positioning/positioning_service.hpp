#pragma once
// swarm-positioning: turns each round's bearing measurements into position estimates.
//
//   schedule (beliefs, participants) + announcements (signal → emitter) + measurements
//     → validate every sample (bad ones are counted by reason and dropped; nothing accepted is lost)
//     → when every listening participant has reported, or at the round's deadline:
//        control::SwarmEstimator (own fixes, anonymous signals, cooperative window)
//     → one PositionEstimates sample, an entry per participant, so the formation knows the round is complete.
//
// It never links libsim and never reads sim/ topics: it sees measurements only.

#include "swarm/control/adjustment.hpp"
#include "swarm/control/estimator.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/scenario/scenario.pb.h"

#include <chrono>
#include <functional>
#include <map>
#include <set>
#include <memory>
#include <optional>
#include <string>

namespace swarm::positioning_service {

struct PositioningOptions {
  int domain = 0;
  bool type_information = false;
  std::chrono::milliseconds round_deadline{2000};  // after the schedule, estimate with what has arrived
};

struct Counters {
  long accepted = 0;
  long musters = 0;  // round-0 measurements received (answered once per drone; not counted as accepted)
  std::map<std::string, long> rejected;  // reason → samples
  long rounds = 0;
  long estimates = 0;
  // Joining a running mission (a restart): rounds older than the first schedule heard are history
  // the durable topics replay. Their measurements prime the estimator's window and are counted
  // here, not as rejections; rounds that never got a schedule are dropped and counted.
  int joined_at_round = 0;     // 0: from the start
  long history_samples = 0;    // measurements and announcements of rounds before joined_at_round
  long history_rounds = 0;     // of them, rounds taken into the estimator's window
  long unscheduled_rounds = 0; // rounds dropped because a newer schedule came and theirs never did
  long odometry_resets = 0;    // a drone's samples came from a new writer (its agent restarted)
};

class PositioningService {
 public:
  PositioningService(const scenario::Mission& mission, PositioningOptions options);
  ~PositioningService();
  int run();
  void stop() { loop_.stop(); }
  [[nodiscard]] const Counters& counters() const { return counters_; }

 private:
  struct Announcement {
    int emitter = -1;
    positioning::Vec2 odometry = positioning::Vec2::Zero();
  };
  struct Round {
    msg::EmitterSchedule schedule;
    bool scheduled = false;
    dds::EventLoop::Clock::time_point deadline;
    std::map<std::uint32_t, Announcement> announcements;  // by signal
    std::map<int, msg::BearingMeasurement> measurements;  // by receiver
  };

  void on_schedule(const msg::EmitterSchedule& s);
  void on_announcement(const msg::EmitterAnnouncement& a, std::uint64_t writer);
  void on_measurement(const msg::BearingMeasurement& m, std::uint64_t writer);
  // A drone's samples from a writer other than the last one: its agent was restarted, and its
  // odometry may have started again from zero (no state file). Its earlier rounds in the window
  // cannot be offset to now: forgotten, counted (odometry_resets).
  void note_writer(std::map<int, std::uint64_t>& last, int drone, std::uint64_t writer, const char* topic, int round);
  void on_muster(const msg::BearingMeasurement& m);
  void answer_musters();
  void on_muster_schedule(const msg::EmitterSchedule& s);
  void reject(const std::string& reason, int receiver, long round, const std::string& detail);
  // Why a measurement cannot be used, or nullopt.
  std::optional<std::pair<std::string, std::string>> validate(const msg::BearingMeasurement& m) const;
  bool complete(const Round& r) const;
  void process_ready(bool deadline_passed);
  void estimate(int round, Round& r);
  // The first schedule: rounds before it are history (joined_at_round).
  void join(int round);
  void prime_window();
  bool history(int round) const { return joined_ > 0 && round < joined_; }
  control::RoundMeasurements round_measurements(int round, const Round& r, const std::function<bool(int)>& known) const;

  [[nodiscard]] int max_rounds_ahead() const;

  control::Formation formation_;
  control::AdjustmentConfig config_;
  PositioningOptions options_;
  control::SwarmEstimator estimator_;
  std::map<int, Round> rounds_;  // open rounds, oldest first
  int last_done_ = 0;            // rounds up to this one are estimated: later samples are stale
  int last_scheduled_ = 0;
  int joined_ = 0;               // the first scheduled round heard (0: none yet)
  bool primed_ = false;          // the history before joined_ is in the estimator's window
  Counters counters_;
  std::map<int, std::uint64_t> measurement_writer_, announcement_writer_;  // by drone: the last writer heard
  std::map<int, int> odometry_reset_round_;  // by drone: the first round of its new writer (rounds before it are the old odometry's)
  bool muster_answer_due_ = false;
  std::int64_t muster_stamp_ns_ = 0;  // the newest muster schedule received (its answer names it)
  std::set<int> mustered_;  // drones whose muster was answered (once: the answer stays in the topic's durable history)
  dds::EventLoop loop_;
  std::unique_ptr<dds::Participant> participant_;
  std::optional<dds::Participant::Writer<msg::PositionEstimates>> estimates_;
};

}  // namespace swarm::positioning_service
