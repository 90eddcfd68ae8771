#pragma once
// swarm-positioning: turns each round's bearing measurements into position estimates.
//
//   schedule (beliefs, participants) + announcements (signal → emitter) + measurements
//     → validate every sample (bad ones are counted by reason and dropped; nothing accepted is lost)
//     → when every listening participant has reported, or at the round's deadline:
//        control::SwarmEstimator (own fixes, anonymous signals, cooperative window)
//     → one PositionEstimate per participant, so the formation knows the round is complete.
//
// It never links libsim and never reads sim/ topics: it sees measurements only.

#include "swarm/control/adjustment.hpp"
#include "swarm/control/estimator.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/scenario/scenario.pb.h"

#include <chrono>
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
};

class PositioningService {
 public:
  PositioningService(const scenario::Scenario& scenario, PositioningOptions options);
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
  void on_announcement(const msg::EmitterAnnouncement& a);
  void on_measurement(const msg::BearingMeasurement& m);
  void on_muster(const msg::BearingMeasurement& m);
  void reject(const std::string& reason, int receiver, long round, const std::string& detail);
  // Why a measurement cannot be used, or nullopt.
  std::optional<std::pair<std::string, std::string>> validate(const msg::BearingMeasurement& m) const;
  bool complete(const Round& r) const;
  void process_ready(bool deadline_passed);
  void estimate(int round, Round& r);

  control::Formation formation_;
  control::AdjustmentConfig config_;
  PositioningOptions options_;
  control::SwarmEstimator estimator_;
  std::map<int, Round> rounds_;  // open rounds, oldest first
  int last_done_ = 0;            // rounds up to this one are estimated: later samples are stale
  int last_scheduled_ = 0;
  Counters counters_;
  std::set<int> mustered_;  // drones whose muster was answered (once: the answer stays in the topic's durable history)
  dds::EventLoop loop_;
  std::unique_ptr<dds::Participant> participant_;
  std::optional<dds::Participant::Writer<msg::PositionEstimate>> estimates_;
};

}  // namespace swarm::positioning_service
