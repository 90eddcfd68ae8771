#include "drone_agent.hpp"

#include "drone_state.hpp"
#include "swarm/dds/convert.hpp"
#include "swarm/dds/service_main.hpp"
#include "swarm/state/state_file_io.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace swarm::drone {
namespace {

using Clock = dds::EventLoop::Clock;
constexpr auto kTick = std::chrono::milliseconds(20);
constexpr auto kMusterPeriod = std::chrono::milliseconds(250);

}  // namespace

DroneAgent::DroneAgent(DroneAgentOptions options, const HardwareFactory& make_hardware, std::optional<DroneState> handed_over)
    : options_(std::move(options)), ids_text_(dds::format_id_list(options_.ids)) {
  const char* source = handed_over ? "new_participant" : "state_file";
  const std::optional<DroneState> saved = handed_over ? std::move(handed_over) : load_state();  // before anyone hears of this drone
  dds::ParticipantOptions po;
  po.domain = options_.domain;
  po.name = "swarm-drone " + ids_text_;
  po.user_data = "swarm-drone ids=" + ids_text_;
  po.type_information = options_.type_information;
  po.lease = dds::kLivelinessLease;  // a dead drone's participant is dropped after this
  po.identity = "drone-" + ids_text_;  // make-pki.sh's name for a process of these drones
  for (int id : options_.ids) po.partitions.push_back(dds::drone_partition(id));
  // Positioning's participants, for the link watchdog (Fast DDS reports a peer as discovered before
  // any authentication, so a pair stuck in it is a peer discovered and never matched).
  participant_ = std::make_unique<dds::Participant>(po, [this](const dds::PeerEvent& e) {
    if (e.user_data != "swarm-positioning") return;
    loop_.post([this, e] {
      if (e.kind == dds::PeerEvent::joined) positioning_peers_.insert(e.guid);
      else positioning_peers_.erase(e.guid);
    });
  });
  loop_.on_idle([this] { flush(); });
  hardware_ = make_hardware(*participant_, [this] { signal_arrived(); });
  for (const HostedDrone& d : hardware_->drones()) {
    Hosted h;
    h.hw = d;
    hosted_.emplace(d.id, h);
  }
  if (saved) resume(*saved, source);
  hardware_->start();
  announcements_.emplace(participant_->writer(dds::kEmitterAnnouncement));
  measurements_.emplace(participant_->writer(dds::kBearingMeasurement));
  if (options_.flying) imu_.emplace(participant_->writer(dds::kImuState));
  participant_->reader(dds::kEmitterSchedule, [this](const msg::EmitterSchedule& s, const auto&) { loop_.post([this, s] { on_schedule(s); }); });
  // One sample per round or step; this process acts on its own drones' entries.
  participant_->reader(dds::kMotionCommands, [this](const msg::MotionCommands& b, const auto&) {
    std::vector<msg::MotionCommand> mine;
    for (const auto& c : b.commands())
      if (hosted_.count(c.drone())) mine.push_back(c);
    if (!mine.empty()) loop_.post([this, mine = std::move(mine)] {
      for (const auto& c : mine) on_command(c);
    });
  });
}

DroneAgent::~DroneAgent() {
  hardware_->flush();
  // Writers and readers go with the participant (before the state their listeners post into), then
  // the hardware whose writers the participant held.
  announcements_.reset();
  measurements_.reset();
  imu_.reset();
  participant_.reset();
  hardware_.reset();
}

std::uint32_t DroneAgent::signal_of(int drone, int round) const {
  // A signal id the receivers cannot read the drone number from (splitmix64 of seed, round, drone).
  std::uint64_t z = options_.seed + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(round * 1031 + drone + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return static_cast<std::uint32_t>((z ^ (z >> 31)) & 0x7fffffffU);
}

void DroneAgent::on_schedule(const msg::EmitterSchedule& s) {
  const int round = static_cast<int>(s.round());
  scheduled_ = true;
  if (round >= 1) started_ = true;
  for (auto& [id, h] : hosted_) {
    if (round <= h.last_participated || !dds::find_participant(s, id)) continue;
    if (h.pending && h.pending->round() >= s.round()) continue;
    h.pending = s;
    h.pending_since = Clock::now();
    advance(h);
  }
}

void DroneAgent::advance_all() {
  for (auto& [id, h] : hosted_) advance(h);
}

void DroneAgent::advance(Hosted& h, bool now) {
  if (!h.pending) return;
  const msg::EmitterSchedule& s = *h.pending;
  const auto waited = Clock::now() - h.pending_since;
  // Adjusting, fly the previous round's command first: the estimator assumes this round's measurement
  // is taken from where that command put the drone. (Flying, the schedule of a step only comes once
  // every drone has flown up to it.)
  if (!options_.flying && h.last_participated > h.last_commanded && waited < options_.command_timeout && !now) return;
  if (!options_.flying && h.last_participated > h.last_commanded)
    spdlog::warn("event=command_missing drone={} round={} waited_ms={}", h.hw.id, h.last_participated, options_.command_timeout.count());
  const bool emitting = dds::emits(s, h.hw.id);
  // Listen until the sensor has heard as many signals as the schedule names (or the timeout:
  // measure what was heard).
  if (!emitting && h.hw.sensor->heard(static_cast<int>(s.round())).size() < s.emitters().size() && waited < options_.listen_timeout && !now)
    return;
  const msg::EmitterSchedule round = std::move(*h.pending);
  h.pending.reset();
  h.last_participated = static_cast<int>(round.round());
  // Saved before acting: a restart does not take part in this round twice.
  after_saving([this, &h, round, emitting] {
    h.hw.airframe->period_began(static_cast<int>(round.round()));
    if (emitting) emit(h, round);
    else listen(h, round);
  });
}

void DroneAgent::emit(Hosted& h, const msg::EmitterSchedule& s) {
  const int round = static_cast<int>(s.round());
  const std::uint32_t signal = signal_of(h.hw.id, round);
  msg::EmitterAnnouncement a;
  a.round(s.round());
  a.signal(signal);
  a.emitter(options_.anonymous ? -1 : h.hw.id);
  a.odometry(dds::to_msg(options_.anonymous ? positioning::Vec2(positioning::Vec2::Constant(std::nan(""))) : h.hw.airframe->odometry()));
  if (options_.flying)
    if (const auto t = h.hw.airframe->track(h.next_step, h.imu)) {
      // The reading it comes from is the one at the start of the step the drone is at.
      a.leads(true);
      a.track().step(static_cast<std::uint32_t>(h.next_step));
      a.track().speed_mps(t->speed_mps);
      a.track().commanded_speed_mps(t->commanded_speed_mps);
      a.track().accel_mps2(t->accel_mps2);
      a.track().heading_rad(t->heading_rad);
      a.track().turn_rate_rad_s(t->turn_rate_rad_s);
      a.track().commanded_turn_rate_rad_s(t->commanded_turn_rate_rad_s);
      a.track().turn_accel_rad_s2(t->turn_accel_rad_s2);
    }
  a.stamp_ns(dds::now_ns());
  h.hw.airframe->transmit(round, options_.flying ? h.next_step : 0, signal);
  announcements_->write(a);
  ++emissions_;
  spdlog::debug("event=emit drone={} round={} signal={}", h.hw.id, round, signal);
}

void DroneAgent::listen(Hosted& h, const msg::EmitterSchedule& s) {
  const int round = static_cast<int>(s.round());
  const control::ReceiverMeasurement m = h.hw.sensor->measure(round);
  if (m.bearings.empty() && m.angles.empty()) {
    // Nothing usable heard (no pair angle from fewer than two signals): positioning reports it unlocated.
    spdlog::warn("event=nothing_heard drone={} round={} signals={} scheduled={}", h.hw.id, round, h.hw.sensor->heard(round).size(),
                 s.emitters().size());
    return;
  }
  msg::BearingMeasurement out;
  out.receiver(h.hw.id);
  out.round(s.round());
  for (const auto& b : m.bearings) {
    msg::SignalBearing sb;
    sb.signal(static_cast<std::uint32_t>(std::get<int>(b.emitter)));
    sb.rad(b.rad);
    out.bearings().push_back(sb);
  }
  for (const auto& a : m.angles) {
    msg::SignalPairAngle pa;
    pa.signal_a(static_cast<std::uint32_t>(std::get<int>(a.a)));
    pa.signal_b(static_cast<std::uint32_t>(std::get<int>(a.b)));
    pa.rad(a.rad);
    out.angles().push_back(pa);
  }
  out.sigma_rad(h.hw.sensor->sigma_rad());
  out.odometry(dds::to_msg(h.hw.airframe->odometry()));
  out.stamp_ns(dds::now_ns());
  measurements_->write(out);
  ++measurements_sent_;
}

void DroneAgent::publish_imu(const Hosted& h) {
  msg::ImuState s;
  s.drone(h.hw.id);
  s.step(static_cast<std::uint32_t>(h.next_step));
  s.speed_mps(h.imu.speed_mps);
  s.heading_rad(h.imu.heading_rad);
  s.stamp_ns(dds::now_ns());
  imu_->write(s);
}

void DroneAgent::fly_step(Hosted& h, const msg::MotionCommand& c) {
  if (c.step() > 100000000u || !std::isfinite(c.speed_mps()) || !std::isfinite(c.yaw_rate_rad_s())) {
    spdlog::warn("event=command_rejected drone={} step={} detail=\"not a step, or not finite\"", h.hw.id, c.step());
    return;
  }
  const int step = static_cast<int>(c.step());
  if (step < h.next_step) return;  // a repeat, or the topic's history
  // A drone taken back after an outage (or restarted) is commanded at the step the mission is at,
  // however far ahead, in steps, the outage put it at the mission's time scale; only a step beyond
  // the plan is not for this flight.
  if (step >= options_.flight_steps) {
    spdlog::warn("event=command_rejected drone={} step={} next_step={} detail=\"beyond the flight plan's {} steps\"", h.hw.id, step, h.next_step,
                 options_.flight_steps);
    return;
  }
  // A schedule still pending for a round measured at or before this step: act on it now, from here.
  if (h.pending && static_cast<int>(h.pending->step()) <= step) advance(h, true);
  if (step > h.next_step) spdlog::warn("event=steps_missed drone={} from={} to={}", h.hw.id, h.next_step, step - 1);
  // Missed steps (a lost command, or an outage) are flown with this one: the airframe keeps flying
  // meanwhile (the formation schedules a drone taken back only once it has caught up).
  for (; h.next_step <= step; ++h.next_step) {
    if (c.kind() == msg::COMMAND_FLIGHT_PLAN) h.hw.airframe->fly_plan(h.next_step);
    else h.hw.airframe->fly(h.next_step, c.speed_mps(), c.yaw_rate_rad_s());
    ++steps_flown_;
  }
  h.imu = h.hw.airframe->imu();
  after_saving([this, &h] { publish_imu(h); });
}

void DroneAgent::on_command(const msg::MotionCommand& c) {
  const auto it = hosted_.find(c.drone());
  if (it == hosted_.end()) return;
  Hosted& h = it->second;
  if (options_.flying) {
    if (c.kind() == msg::COMMAND_VELOCITY || c.kind() == msg::COMMAND_FLIGHT_PLAN) fly_step(h, c);
    return;
  }
  const int round = static_cast<int>(c.round());
  // Keeping station, a hold for a round period it was not scheduled in is a silent period: it
  // passed (the simulated body drifts) and is held like a zero move (its pose reported for it).
  // Apart from last_commanded: a formation restarted without its state file may schedule that
  // round number again, and this drone must then fly its command.
  if (options_.keeps_station && round > h.last_participated && round > h.last_commanded && round > h.last_held &&
      c.kind() == msg::COMMAND_DISPLACEMENT && c.displacement().x() == 0.0 && c.displacement().y() == 0.0) {
    h.last_held = round;
    after_saving([this, &h, round] {
      h.hw.airframe->period_began(round);
      h.hw.airframe->move_by(round, positioning::Vec2::Zero());
      state_changed_ = true;
    });
    return;
  }
  // Only the command answering the round this drone took part in (a restarted drone receives the
  // last commands from the topic's history, and a repeat is not flown twice).
  if (round <= h.last_commanded || round != h.last_participated) return;
  h.last_commanded = round;
  // Saved before flying it (a restart does not fly it twice), and again after (where the airframe is).
  after_saving([this, &h, round, c] {
    if (c.kind() == msg::COMMAND_DISPLACEMENT) h.hw.airframe->move_by(round, dds::from_msg(c.displacement()));
    ++commands_flown_;
    state_changed_ = true;
  });
  advance(h);  // its next round, if pending, is acted on after the move (the actions keep their order)
}

// A drone agent killed and started again with the same --state-file goes on where it was: the
// rounds it took part in are not taken part in again, the command it flew is not flown again (the
// command topic's history brings it back), the one it had not flown yet is, and the airframe gets
// back its pose and odometry (positioning offsets a drone's earlier rounds by that odometry). The
// state is saved before the agent acts on a round or a displacement command (at most once: killed
// in between, that round or command is skipped, and the next round's estimate shows where the drone
// is), and after a control step (at least once: killed in between, the step is flown again, 0.1 s).
std::optional<DroneState> DroneAgent::load_state() {
  if (options_.state_file.empty() || !state::exists(options_.state_file)) return std::nullopt;
  try {
    return read_drone_state(options_.state_file, options_.ids);
  } catch (const std::exception& e) {
    // Started afresh rather than not at all (a restart policy would only repeat the refusal): its
    // odometry starts again, which positioning notices (odometry_resets).
    spdlog::error("event=state_file_rejected detail=\"{}\" action=fresh_start", e.what());
    return std::nullopt;
  }
}

void DroneAgent::resume(const DroneState& state, const char* source) {
  int round = 0;
  for (auto& [id, h] : hosted_) {
    const HostedState& saved = state.at(id);
    h.last_participated = saved.last_participated;
    h.last_commanded = saved.last_commanded;
    h.next_step = saved.next_step;
    h.hw.airframe->recall(saved.airframe);
    round = std::max(round, saved.last_participated);
  }
  started_ = round >= 1;
  spdlog::info("event=resumed source={} drones={} last_round={} next_step={}", source, ids_text_, round,
               hosted_.begin()->second.next_step);
}

constexpr std::size_t kMaxWaitingActions = 256;

void DroneAgent::after_saving(std::function<void()> action) {
  state_changed_ = true;
  if (options_.flying) {  // see drone_agent.hpp
    flush();
    action();
    return;
  }
  actions_.push_back(std::move(action));
  // A loop that never runs dry (a saturated process) still acts: at most this many wait.
  if (actions_.size() >= kMaxWaitingActions) flush();
}

void DroneAgent::flush() {
  while (state_changed_ || !actions_.empty()) {
    if (state_changed_) save();
    state_changed_ = false;
    std::vector<std::function<void()>> now;
    now.swap(actions_);
    for (auto& a : now) a();
  }
}

DroneState DroneAgent::snapshot() const {
  DroneState state;
  for (const auto& [id, h] : hosted_) state[id] = {h.last_participated, h.last_commanded, h.next_step, h.hw.airframe->remember()};
  return state;
}

void DroneAgent::save() {
  if (options_.state_file.empty()) return;
  try {
    write_drone_state(options_.state_file, snapshot());
  } catch (const std::exception& e) {
    // The mission goes on; only a restart would lose what could not be written.
    ++state_write_failures_;
    spdlog::error("event=state_write_failed detail=\"{}\" total={}", e.what(), state_write_failures_);
  }
}

// The muster (see swarm.idl): an empty round-0 measurement per hosted drone. Positioning answers
// with a round-0 estimate, and the formation starts once it has heard every drone that way, so round 1
// cannot be lost to a discovery that is still under way. Repeated until round 1: a positioning
// service that joins (or matches this writer) late still hears it.
void DroneAgent::muster() {
  for (const auto& [id, h] : hosted_) {
    msg::BearingMeasurement m;
    m.receiver(id);
    m.round(0);
    m.stamp_ns(dds::now_ns());
    measurements_->write(m);
  }
}

// Scheduled, with positioning discovered, a drone's measurements have a reader: positioning's. None
// for unmatched_timeout is a pair that will not match by itself. (A positioning that stopped has
// left; a killed one stays discovered and matched until its lease, 20 s; a restarted one matches
// anew; an unreachable one is matched until its lease, then has left.)
bool DroneAgent::link_stuck() {
  if (options_.unmatched_timeout.count() <= 0 || !scheduled_ || positioning_peers_.empty() || measurements_->matched() > 0) {
    unmatched_since_.reset();
    return false;
  }
  const auto now = Clock::now();
  if (!unmatched_since_) unmatched_since_ = now;
  return now - *unmatched_since_ >= options_.unmatched_timeout;
}

int DroneAgent::run() {
  if (options_.flying)
    for (auto& [id, h] : hosted_) {  // the state before the first step
      h.imu = h.hw.airframe->imu();
      publish_imu(h);
    }
  spdlog::info("event=start drones={} domain={} flying={}", ids_text_, options_.domain, options_.flying);
  auto next_muster = Clock::now();
  while (loop_.run_until(Clock::now() + kTick)) {
    if (!started_ && Clock::now() >= next_muster) {
      muster();
      next_muster = Clock::now() + kMusterPeriod;
    }
    advance_all();
    flush();
    if (link_stuck()) {
      spdlog::warn("event=link_stuck drones={} detail=\"scheduled, positioning discovered, and no reader matched this process's measurements "
                   "for {} ms\" action=new_participant",
                   ids_text_, options_.unmatched_timeout.count());
      return kNewParticipant;
    }
  }
  flush();
  spdlog::info("event=stop measurements={} emissions={} commands={} steps={} state_write_failures={}", measurements_sent_, emissions_,
               commands_flown_, steps_flown_, state_write_failures_);
  return 0;
}

}  // namespace swarm::drone
