#include "drone_agent.hpp"

#include "swarm/dds/convert.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>

namespace swarm::drone {
namespace {

using Clock = dds::EventLoop::Clock;
constexpr auto kTick = std::chrono::milliseconds(20);
constexpr auto kMusterPeriod = std::chrono::milliseconds(250);

}  // namespace

DroneAgent::DroneAgent(const scenario::Scenario& scenario, DroneAgentOptions options) : options_(std::move(options)) {
  for (int id : options_.ids) {
    Hosted h;
    h.id = id;
    h.drone = std::make_unique<SimulatedDrone>(scenario, id, options_.seed, field_);
    hosted_.emplace(id, std::move(h));
  }
  dds::ParticipantOptions po;
  po.domain = options_.domain;
  po.name = fmt::format("swarm-drone {}", fmt::join(options_.ids, ","));
  po.user_data = fmt::format("swarm-drone ids={}", fmt::join(options_.ids, ","));
  po.type_information = options_.type_information;
  po.lease = dds::kLivelinessLease;  // a dead drone's participant is dropped after this
  participant_ = std::make_unique<dds::Participant>(po);
  announcements_.emplace(participant_->writer(dds::kEmitterAnnouncement));
  measurements_.emplace(participant_->writer(dds::kBearingMeasurement));
  truth_.emplace(participant_->writer(dds::kGroundTruth));
  participant_->reader(dds::kEmitterSchedule, [this](const msg::EmitterSchedule& s, const auto&) { loop_.post([this, s] { on_schedule(s); }); });
  // A content filter: only the emitting drones' truth (the simulated signal) is sent to the drones,
  // not everyone's per-round pose. (Filtering motion commands by drone id was measured slower at
  // 100 drones, 263 ms against 200 ms p50 round latency: the writer evaluates every reader's filter.)
  participant_->reader(dds::kMotionCommand, [this](const msg::MotionCommand& c, const auto&) { loop_.post([this, c] { on_command(c); }); });
  participant_->reader(
      dds::kGroundTruth, [this](const msg::GroundTruth& g, const auto&) { loop_.post([this, g] { on_ground_truth(g); }); }, {},
      {"emitting = TRUE", {}});
}

DroneAgent::~DroneAgent() {
  // The final poses must reach the scorer.
  truth_->wait_acknowledged(std::chrono::milliseconds(1000));
  // Writers and readers go with the participant (before the state their listeners post into).
  announcements_.reset();
  measurements_.reset();
  truth_.reset();
  participant_.reset();
}

std::uint32_t DroneAgent::signal_of(int drone, int round) const {
  // A signal id the receivers cannot read the drone number from (splitmix64 of seed, round, drone).
  std::uint64_t z = options_.seed + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(round * 1031 + drone + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return static_cast<std::uint32_t>((z ^ (z >> 31)) & 0x7fffffffU);
}

void DroneAgent::publish_pose(const Hosted& h, int round, bool emitting, std::uint32_t signal) {
  const sim::Body& b = h.drone->body();
  msg::GroundTruth g;
  g.drone(h.id);
  g.round(static_cast<std::uint32_t>(round));
  g.emitting(emitting);
  g.signal(signal);
  g.x(b.position.x());
  g.y(b.position.y());
  g.z(b.position.z());
  g.roll(b.attitude.x());
  g.pitch(b.attitude.y());
  g.yaw(b.attitude.z());
  g.stamp_ns(dds::now_ns());
  truth_->write(g);
}

void DroneAgent::on_ground_truth(const msg::GroundTruth& g) {
  if (!g.emitting()) return;
  sim::Body b;
  b.id = g.drone();
  b.position = Eigen::Vector3d(g.x(), g.y(), g.z());
  b.attitude = Eigen::Vector3d(g.roll(), g.pitch(), g.yaw());
  field_->add(static_cast<int>(g.round()), g.signal(), b);
  signals_by_emitter_[static_cast<int>(g.round())][g.drone()] = g.signal();
  for (auto& [id, h] : hosted_) advance(h);
}

void DroneAgent::on_schedule(const msg::EmitterSchedule& s) {
  const int round = static_cast<int>(s.round());
  if (round >= 1) started_ = true;
  for (auto& [id, h] : hosted_) {
    if (round <= h.last_participated || !dds::find_participant(s, id)) continue;
    if (h.pending && h.pending->round() >= s.round()) continue;
    h.pending = s;
    h.pending_since = Clock::now();
    advance(h);
  }
  field_->forget_before(round - 2);
  signals_by_emitter_.erase(signals_by_emitter_.begin(), signals_by_emitter_.lower_bound(round - 2));
}

void DroneAgent::advance(Hosted& h) {
  if (!h.pending) return;
  const msg::EmitterSchedule& s = *h.pending;
  const auto waited = Clock::now() - h.pending_since;
  // Fly the previous round's command first: the estimator assumes this round's measurement is taken
  // from where that command put the drone.
  if (h.last_participated > h.last_commanded && waited < options_.command_timeout) return;
  if (h.last_participated > h.last_commanded)
    spdlog::warn("event=command_missing drone={} round={} waited_ms={}", h.id, h.last_participated, options_.command_timeout.count());
  if (dds::emits(s, h.id)) {
    emit(h, s);
  } else {
    // Listen until every scheduled emitter's signal is in (or the timeout: measure what was heard).
    const auto& emitted = signals_by_emitter_[static_cast<int>(s.round())];
    const bool all = std::all_of(s.emitters().begin(), s.emitters().end(), [&](int e) { return emitted.count(e) > 0; });
    if (!all && waited < options_.listen_timeout) return;
    listen(h, s);
  }
  h.last_participated = static_cast<int>(s.round());
  h.pending.reset();
}

void DroneAgent::emit(Hosted& h, const msg::EmitterSchedule& s) {
  const int round = static_cast<int>(s.round());
  const std::uint32_t signal = signal_of(h.id, round);
  msg::EmitterAnnouncement a;
  a.round(s.round());
  a.signal(signal);
  a.emitter(options_.anonymous ? -1 : h.id);
  a.odometry(dds::to_msg(options_.anonymous ? positioning::Vec2(positioning::Vec2::Constant(std::nan(""))) : h.drone->odometry()));
  a.stamp_ns(dds::now_ns());
  announcements_->write(a);
  publish_pose(h, round, true, signal);  // the simulated signal itself
  ++emissions_;
  spdlog::debug("event=emit drone={} round={} signal={}", h.id, round, signal);
}

void DroneAgent::listen(Hosted& h, const msg::EmitterSchedule& s) {
  const int round = static_cast<int>(s.round());
  std::vector<std::uint32_t> signals;  // schedule order
  const auto& emitted = signals_by_emitter_[round];
  for (int e : s.emitters())
    if (const auto it = emitted.find(e); it != emitted.end()) signals.push_back(it->second);
  const control::ReceiverMeasurement m = h.drone->measure(round, signals);
  if (m.bearings.empty() && m.angles.empty()) {
    // Nothing usable heard (no pair angle from fewer than two signals): positioning reports it unlocated.
    spdlog::warn("event=nothing_heard drone={} round={} signals={} scheduled={}", h.id, round, signals.size(), s.emitters().size());
    return;
  }
  msg::BearingMeasurement out;
  out.receiver(h.id);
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
  out.sigma_rad(h.drone->sigma_rad());
  out.odometry(dds::to_msg(h.drone->odometry()));
  out.stamp_ns(dds::now_ns());
  measurements_->write(out);
  ++measurements_sent_;
  spdlog::debug("event=measure drone={} round={} signals={}", h.id, round, signals.size());
}

void DroneAgent::on_command(const msg::MotionCommand& c) {
  const auto it = hosted_.find(c.drone());
  if (it == hosted_.end()) return;
  Hosted& h = it->second;
  const int round = static_cast<int>(c.round());
  // Only the command answering the round this drone took part in (a restarted drone receives the
  // last commands from the topic's history, and a repeat is not flown twice).
  if (round <= h.last_commanded || round != h.last_participated) return;
  if (c.kind() == msg::COMMAND_DISPLACEMENT) h.drone->move_by(dds::from_msg(c.displacement()));
  h.last_commanded = round;
  ++commands_flown_;
  publish_pose(h, round, false, 0);  // for scoring outside the estimator
  advance(h);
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

int DroneAgent::run() {
  for (auto& [id, h] : hosted_) publish_pose(h, 0, false, 0);
  spdlog::info("event=start drones={} domain={}", fmt::join(options_.ids, ","), options_.domain);
  auto next_muster = Clock::now();
  while (loop_.run_until(Clock::now() + kTick)) {
    if (!started_ && Clock::now() >= next_muster) {
      muster();
      next_muster = Clock::now() + kMusterPeriod;
    }
    for (auto& [id, h] : hosted_) advance(h);
  }
  spdlog::info("event=stop measurements={} emissions={} commands={}", measurements_sent_, emissions_, commands_flown_);
  return 0;
}

}  // namespace swarm::drone
