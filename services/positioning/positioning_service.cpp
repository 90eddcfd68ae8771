#include "positioning_service.hpp"

#include "measurement_check.hpp"

#include "swarm/control/scenario_config.hpp"
#include "swarm/dds/convert.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

namespace swarm::positioning_service {
namespace {

using Clock = dds::EventLoop::Clock;
constexpr int kMaxRoundsAhead = 2;  // measurements may overtake their schedule by this much
// Before the first schedule a (re)started service does not know the round: it keeps at most this
// many rounds of what the durable topics replay (a window and a little more), the newest.
constexpr std::size_t kMaxRoundsBeforeJoin = 8;

bool finite(const msg::Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

}  // namespace

PositioningService::PositioningService(const scenario::Mission& mission, PositioningOptions options)
    : formation_(control::formation_from_spec(mission.formation())),
      config_(control::adjustment_config(mission)),
      options_(options),
      estimator_(formation_, config_) {
  dds::ParticipantOptions po;
  po.domain = options_.domain;
  po.name = "swarm-positioning";
  po.user_data = "swarm-positioning";
  po.identity = "positioning";
  po.type_information = options_.type_information;
  participant_ = std::make_unique<dds::Participant>(po);
  estimates_.emplace(participant_->writer(dds::kPositionEstimates));
  loop_.on_idle([this] { answer_musters(); });
  participant_->reader(dds::kEmitterSchedule, [this](const msg::EmitterSchedule& s, const auto&) { loop_.post([this, s] { on_schedule(s); }); });
  participant_->reader(dds::kEmitterAnnouncement,
                       [this](const msg::EmitterAnnouncement& a, const auto& meta) {
                         loop_.post([this, a, writer = meta.publication_handle] { on_announcement(a, writer); });
                       });
  participant_->reader(
      dds::kBearingMeasurement,
      [this](const msg::BearingMeasurement& m, const auto& meta) {
        loop_.post([this, m, writer = meta.publication_handle] { on_measurement(m, writer); });
      },
      [](std::uint64_t writer, bool alive) { spdlog::info("event=liveliness writer={:016x} alive={}", writer, alive); });
}

PositioningService::~PositioningService() {
  if (!estimates_->wait_acknowledged(std::chrono::milliseconds(1000))) spdlog::warn("event=flush_timeout topic=swarm/position_estimates");
  estimates_.reset();
  participant_.reset();
}

// Keeping station, the formation may leave up to keep_station_rounds periods silent between two
// schedules: a measurement of the next round may still overtake its schedule.
int PositioningService::max_rounds_ahead() const { return kMaxRoundsAhead + config_.keep_station_rounds; }

void PositioningService::reject(const std::string& reason, int receiver, long round, const std::string& detail) {
  ++counters_.rejected[reason];
  spdlog::warn("event=rejected reason={} receiver={} round={} detail=\"{}\" total_{}={}", reason, receiver, round, detail, reason,
               counters_.rejected[reason]);
}

std::optional<std::pair<std::string, std::string>> PositioningService::validate(const msg::BearingMeasurement& m) const {
  MeasurementContext c;
  c.last_done = last_done_;
  c.last_scheduled = last_scheduled_;
  c.joined = joined_ > 0;
  c.max_rounds_ahead = max_rounds_ahead();
  if (const auto it = rounds_.find(static_cast<int>(m.round())); it != rounds_.end()) {
    if (it->second.scheduled) c.schedule = &it->second.schedule;
    c.duplicate = it->second.measurements.count(m.receiver()) > 0;
  }
  return check_measurement(m, formation_, config_.model, c);
}

void PositioningService::note_writer(std::map<int, std::uint64_t>& last, int drone, std::uint64_t writer, const char* topic, int round) {
  if (!formation_.slot(drone)) return;
  const auto [it, first] = last.try_emplace(drone, writer);
  if (first || it->second == writer) return;
  it->second = writer;
  estimator_.forget_odometry(drone);
  auto& reset = odometry_reset_round_[drone];
  reset = std::max(reset, round);
  ++counters_.odometry_resets;
  spdlog::warn("event=odometry_reset drone={} topic={} writer={:016x} detail=\"a new writer: its earlier rounds leave the window\" total={}", drone,
               topic, writer, counters_.odometry_resets);
}

void PositioningService::on_measurement(const msg::BearingMeasurement& m, std::uint64_t writer) {
  if (!participant_->speaks_for(writer, m.receiver())) {
    reject("impersonation", m.receiver(), static_cast<long>(m.round()),
           fmt::format("written by writer {:016x}, whose credentials do not speak for drone {}", writer, m.receiver()));
    return;
  }
  if (m.round() == 0) return on_muster(m);
  if (history(static_cast<int>(m.round())) && primed_) {
    ++counters_.history_samples;  // replayed after the window was rebuilt: the earlier instance used it
    return;
  }
  if (const auto why = validate(m)) {
    reject(why->first, m.receiver(), static_cast<long>(m.round()), why->second);
    return;
  }
  ++counters_.accepted;
  // Only an accepted sample of a round under way speaks for the drone's writer (a rejected one, a
  // muster or history does not).
  note_writer(measurement_writer_, m.receiver(), writer, "measurement", static_cast<int>(m.round()));
  rounds_[static_cast<int>(m.round())].measurements.emplace(m.receiver(), m);
  if (joined_ == 0 && rounds_.size() > kMaxRoundsBeforeJoin) rounds_.erase(rounds_.begin());
  process_ready(false);
}

// A drone's muster (swarm.idl): answered with a round-0 estimate that holds no position, so the
// formation knows this service hears the drone before it schedules round 1. The drone repeats its
// muster until round 1; the answer is written once and stays in the topic's durable history.
void PositioningService::on_muster(const msg::BearingMeasurement& m) {
  if (!formation_.slot(m.receiver())) {
    reject("unknown_receiver", m.receiver(), 0, fmt::format("muster of drone {}, which is not in the formation", m.receiver()));
    return;
  }
  if (!m.bearings().empty() || !m.angles().empty()) {
    reject("malformed", m.receiver(), 0, "a round-0 measurement is a muster and carries no bearings or angles");
    return;
  }
  ++counters_.musters;
  if (!mustered_.insert(m.receiver()).second) return;  // answered already: a formation joining later reads it from history
  muster_answer_due_ = true;  // written once the burst of samples is taken (answer_musters)
}

// A formation's muster (a new one, or one restarted mid-mission): answered with every drone heard,
// the newest round scheduled and the muster's stamp, after everything this writer wrote before
// (swarm.idl, PositionEstimates).
void PositioningService::on_muster_schedule(const msg::EmitterSchedule& s) {
  if (s.stamp_ns() == muster_stamp_ns_) return;  // the same muster again (a late reader's history)
  muster_stamp_ns_ = s.stamp_ns();
  muster_answer_due_ = true;
}

// One round-0 sample naming every drone heard so far: a burst of musters costs one write, and the
// latest answer in the topic's durable history names them all.
void PositioningService::answer_musters() {
  if (!muster_answer_due_) return;
  muster_answer_due_ = false;
  msg::PositionEstimates answer;
  answer.round(0);
  for (int id : mustered_) {
    msg::PositionEstimate e;
    e.drone(id);
    e.round(0);
    e.status(msg::ESTIMATE_NO_MEASUREMENT);
    e.method(msg::METHOD_NONE);
    e.position(dds::to_msg(positioning::Vec2(positioning::Vec2::Constant(std::nan("")))));
    e.heading_rad(std::nan(""));
    e.cov_xx(std::nan(""));
    e.cov_xy(std::nan(""));
    e.cov_yy(std::nan(""));
    e.residual_rad(std::nan(""));
    e.stamp_ns(dds::now_ns());
    answer.estimates().push_back(std::move(e));
  }
  answer.stamp_ns(dds::now_ns());
  answer.muster_stamp_ns(muster_stamp_ns_);
  answer.scheduled_round(static_cast<std::uint32_t>(std::max(last_scheduled_, 0)));
  estimates_->write(answer);
}

void PositioningService::on_announcement(const msg::EmitterAnnouncement& a, std::uint64_t writer) {
  const int round = static_cast<int>(a.round());
  if (a.emitter() >= 0 && !participant_->speaks_for(writer, a.emitter())) {
    reject("impersonation", a.emitter(), round, fmt::format("an announcement by writer {:016x}, whose credentials do not speak for drone {}", writer, a.emitter()));
    return;
  }
  if (history(round) && primed_) {
    ++counters_.history_samples;
    return;
  }
  if (round <= last_done_ || (joined_ > 0 && round > last_scheduled_ + max_rounds_ahead())) return;  // late or unscheduled: nothing to do with it
  if (a.emitter() >= 0 && !formation_.slot(a.emitter())) {
    reject("unknown_emitter", a.emitter(), round, fmt::format("signal {} announced by drone {} outside the formation", a.signal(), a.emitter()));
    return;
  }
  if (a.emitter() >= 0) note_writer(announcement_writer_, a.emitter(), writer, "announcement", round);
  Announcement an;
  an.emitter = a.emitter();
  if (a.emitter() >= 0 && finite(a.odometry())) an.odometry = dds::from_msg(a.odometry());
  rounds_[round].announcements.emplace(a.signal(), an);
  if (joined_ == 0 && rounds_.size() > kMaxRoundsBeforeJoin) rounds_.erase(rounds_.begin());
  process_ready(false);
}

void PositioningService::on_schedule(const msg::EmitterSchedule& s) {
  const int round = static_cast<int>(s.round());
  if (round == 0) return on_muster_schedule(s);
  if (round <= last_done_ || (rounds_.count(round) && rounds_.at(round).scheduled)) return;
  if (joined_ == 0) join(round);
  Round& r = rounds_[round];
  r.schedule = s;
  r.scheduled = true;
  r.deadline = Clock::now() + options_.round_deadline;
  last_scheduled_ = std::max(last_scheduled_, round);
  // A measurement that came before its schedule is checked against it now.
  for (auto it = r.measurements.begin(); it != r.measurements.end();) {
    if (!dds::find_participant(s, it->first) || dds::emits(s, it->first)) {
      reject("not_a_listener", it->first, round, "arrived before the schedule, which does not list it as listening");
      --counters_.accepted;
      it = r.measurements.erase(it);
    } else {
      ++it;
    }
  }
  process_ready(false);
}

bool PositioningService::complete(const Round& r) const {
  if (!r.scheduled) return false;
  for (const auto& p : r.schedule.participants())
    if (!dds::emits(r.schedule, p.drone()) && !r.measurements.count(p.drone())) return false;
  // Every signal a measurement names must be announced (named or anonymous).
  for (const auto& [id, m] : r.measurements) {
    for (const auto& b : m.bearings())
      if (!r.announcements.count(b.signal())) return false;
    for (const auto& a : m.angles())
      if (!r.announcements.count(a.signal_a()) || !r.announcements.count(a.signal_b())) return false;
  }
  return true;
}

// The first schedule heard says which round the mission is in. Rounds before it were estimated by
// an earlier instance of this service (its estimates are in the topic's durable history): their
// replayed measurements rebuild the estimator's window (prime_window) and nothing is published.
void PositioningService::join(int round) {
  joined_ = round;
  counters_.joined_at_round = round > 1 ? round : 0;
  primed_ = round <= 1;
}

// When the first round of this instance is about to be estimated, the history the durable topics
// replayed (in one burst, in no particular order across topics) is in: oldest round first, into the
// window.
void PositioningService::prime_window() {
  primed_ = true;
  for (auto it = rounds_.begin(); it != rounds_.end() && it->first < joined_;) {
    counters_.history_samples += static_cast<long>(it->second.measurements.size() + it->second.announcements.size());
    if (!it->second.measurements.empty()) {
      estimator_.remember(round_measurements(it->first, it->second, [this](int id) { return formation_.slot(id).has_value(); }));
      ++counters_.history_rounds;
    }
    it = rounds_.erase(it);
  }
  last_done_ = std::max(last_done_, joined_ - 1);
  spdlog::info("event=joined round={} history_rounds={} history_samples={} window={}", joined_, counters_.history_rounds,
               counters_.history_samples, estimator_.window_size());
}

void PositioningService::process_ready(bool deadline_passed) {
  if (joined_ > 0 && !primed_) {
    const auto first = rounds_.find(joined_);
    if (first == rounds_.end()) return;
    const bool newer = std::next(first) != rounds_.end() && std::next(first)->second.scheduled;
    if (!complete(first->second) && !(deadline_passed && Clock::now() >= first->second.deadline) && !newer) return;
    prime_window();
  }
  // Rounds in order: the cooperative window needs them so. A newer schedule closes older rounds.
  while (!rounds_.empty()) {
    auto it = rounds_.begin();
    Round& r = it->second;
    if (!r.scheduled) {
      if (it->first <= last_done_) {
        rounds_.erase(it);
        continue;
      }
      // A newer round is scheduled and this one never was: the schedule writer keeps only its
      // latest sample, so this round's schedule is gone for good (it waited here for ever).
      const bool superseded = std::any_of(std::next(it), rounds_.end(), [](const auto& e) { return e.second.scheduled; });
      if (!superseded) return;
      ++counters_.unscheduled_rounds;
      spdlog::warn("event=unscheduled_round round={} measurements={} total_unscheduled={}", it->first, r.measurements.size(),
                   counters_.unscheduled_rounds);
      rounds_.erase(it);
      continue;
    }
    const bool newer = std::next(it) != rounds_.end() && std::next(it)->second.scheduled;
    const bool due = deadline_passed && Clock::now() >= r.deadline;
    if (!complete(r) && !due && !newer) return;
    estimate(it->first, r);
    last_done_ = it->first;
    rounds_.erase(it);
  }
}

control::RoundMeasurements PositioningService::round_measurements(int round, const Round& r, const std::function<bool(int)>& known) const {
  control::RoundMeasurements m;
  m.round = round;
  std::set<int> announced;
  for (const auto& [signal, a] : r.announcements)
    if (a.emitter >= 0 && known(a.emitter)) {
      announced.insert(a.emitter);
      m.odometry[a.emitter] = a.odometry;
    }
  for (int id : r.schedule.emitters())
    if (announced.count(id)) m.emitters.push_back(id);
  for (int id : announced)  // announced without being scheduled: still a known emitter
    if (std::find(m.emitters.begin(), m.emitters.end(), id) == m.emitters.end()) m.emitters.push_back(id);
  auto source = [&](std::uint32_t signal) -> positioning::SourceRef {
    const auto it = r.announcements.find(signal);
    if (it != r.announcements.end() && it->second.emitter >= 0 && known(it->second.emitter)) return it->second.emitter;
    return dds::anonymous_source(signal);
  };
  for (const auto& [id, sample] : r.measurements) {
    if (!known(id)) continue;
    control::ReceiverMeasurement rm;
    rm.receiver = id;
    for (const auto& b : sample.bearings()) rm.bearings.push_back({source(b.signal()), b.rad()});
    for (const auto& a : sample.angles()) rm.angles.push_back({source(a.signal_a()), source(a.signal_b()), a.rad()});
    m.receivers.push_back(std::move(rm));
    m.odometry[id] = dds::from_msg(sample.odometry());
  }
  return m;
}

void PositioningService::estimate(int round, Round& r) {
  const auto started = Clock::now();
  control::SwarmBelief beliefs;
  for (const auto& p : r.schedule.participants())
    if (formation_.slot(p.drone())) beliefs[p.drone()] = dds::from_msg(p);

  const control::RoundMeasurements m = round_measurements(round, r, [&](int id) { return beliefs.count(id) > 0; });
  const control::RoundEstimates out = estimator_.estimate(m, beliefs);
  // A round older than a drone's odometry reset, estimated only now (it was still open when the new
  // writer was heard), carries the old odometry into the window: forget it there too.
  for (auto it = odometry_reset_round_.begin(); it != odometry_reset_round_.end();) {
    if (it->second > round) estimator_.forget_odometry(it->first);
    it = it->second <= round + 1 ? odometry_reset_round_.erase(it) : std::next(it);
  }

  // One estimate per participant, all in one sample.
  std::map<int, msg::PositionEstimate> by_drone;
  for (const control::DroneFix& f : out.fixes) by_drone[f.estimate.drone] = dds::to_msg(round, f);
  for (const auto& [id, b] : beliefs) {
    if (by_drone.count(id)) continue;
    msg::PositionEstimate e;
    e.drone(id);
    e.round(static_cast<std::uint32_t>(round));
    e.method(msg::METHOD_NONE);
    e.heading_rad(std::nan(""));
    const auto why = out.unlocated.find(id);
    e.status(b.trusted ? msg::ESTIMATE_REFERENCE
             : why != out.unlocated.end() ? dds::status_from_code(why->second)
                                          : msg::ESTIMATE_NO_MEASUREMENT);
    e.stamp_ns(dds::now_ns());
    by_drone[id] = e;
  }
  int outliers = 0;
  for (const auto& [id, n] : out.outliers) {
    outliers += n;
    if (const auto it = by_drone.find(id); it != by_drone.end()) it->second.outliers(static_cast<std::uint32_t>(n));
  }
  msg::PositionEstimates batch;
  batch.round(static_cast<std::uint32_t>(round));
  batch.estimates().reserve(by_drone.size());
  for (auto& [id, e] : by_drone) batch.estimates().push_back(std::move(e));
  batch.stamp_ns(dds::now_ns());
  estimates_->write(batch);
  ++counters_.rounds;
  counters_.estimates += static_cast<long>(out.fixes.size());
  std::string codes;
  for (const auto& [code, n] : out.rejected) codes += fmt::format("{}{}:{}", codes.empty() ? "" : ",", code, n);
  spdlog::info("event=round round={} measurements={} fixes={} cooperative={} unlocated={} outliers={} codes={} ms={:.2f}", round,
               r.measurements.size(), out.fixes.size(), out.cooperative, out.unlocated.size(), outliers, codes.empty() ? "-" : codes,
               std::chrono::duration<double, std::milli>(Clock::now() - started).count());
}

int PositioningService::run() {
  spdlog::info("event=start domain={} model={} estimation={}", options_.domain,
               config_.model == positioning::MeasurementModel::bearings ? "bearings" : "pair_angles",
               config_.estimation == control::Estimation::cooperative ? "cooperative" : "individual");
  while (loop_.run_until(Clock::now() + std::chrono::milliseconds(50))) {
    answer_musters();  // also here: a loop that never runs dry (saturated) never calls its idle hook
    process_ready(true);
  }
  std::string rejected;
  long total = 0;
  for (const auto& [reason, n] : counters_.rejected) {
    rejected += fmt::format(" rejected_{}={}", reason, n);
    total += n;
  }
  spdlog::info("event=stop rounds={} musters={} accepted={} estimates={} rejected={}{} joined_at_round={} history_samples={} "
               "history_rounds={} unscheduled_rounds={} odometry_resets={}",
               counters_.rounds, counters_.musters, counters_.accepted, counters_.estimates, total, rejected, counters_.joined_at_round,
               counters_.history_samples, counters_.history_rounds, counters_.unscheduled_rounds, counters_.odometry_resets);
  return 0;
}

}  // namespace swarm::positioning_service
