#include "swarm/control/flight_mission.hpp"

#include "swarm/positioning/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarm::control {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

}  // namespace

std::vector<LegSpan> leg_spans(const scenario::FlightPlan& plan) {
  std::vector<LegSpan> out;
  int first = 0;
  for (const scenario::Leg& leg : plan.leg()) {
    const int n = static_cast<int>(std::lround(leg.duration_s() / plan.time_step_s()));
    out.push_back({first, n, leg.speed_mps(), leg.turn_rate_deg_s() * kDegToRad});
    first += n;
  }
  return out;
}

int steps_per_round(const scenario::FlightPlan& plan) {
  return std::max(1, static_cast<int>(std::lround(plan.round_period_s() / plan.time_step_s())));
}

FlightMission::FlightMission(Formation formation, FlightGains gains, const scenario::FlightPlan& plan, int max_emitters)
    : formation_(formation),
      gains_(gains),
      controller_(formation, gains),
      policy_(formation, max_emitters),
      dt_(plan.time_step_s()),
      steps_per_round_(control::steps_per_round(plan)),
      legs_(leg_spans(plan)),
      leader_(formation.origin_id()) {
  steps_ = legs_.empty() ? 0 : legs_.back().first_step + legs_.back().steps;
  for (int id : formation_.ids()) present_.insert(id);
}

void FlightMission::drone_lost(int drone) { present_.erase(drone); }
void FlightMission::drone_joined(int drone) {
  if (formation_.slot(drone)) present_.insert(drone);
}

void FlightMission::imu(int drone, int step, const ImuState& state) {
  imu_[drone] = state;
  if (emission_step(step)) round_heading_[round_of(step)][drone] = state.heading_rad;
}

RoundPlan FlightMission::plan(int step) {
  RoundPlan p;
  p.round = round_of(step);
  SwarmBelief planned;
  for (int id : present_) planned[id];
  p.emitters = policy_.select(p.round, planned);
  for (int id : present_) {
    DroneBelief b;
    const bool emits = std::find(p.emitters.begin(), p.emitters.end(), id) != p.emitters.end();
    // Emitters define the frame at their slots; a receiver's own estimate is its prior.
    b.position = emits || id == leader_ ? *formation_.slot(id) : controller_.estimate(id).value_or(*formation_.slot(id));
    b.trusted = id == leader_;
    p.participants[id] = b;
  }
  emissions_total_ += static_cast<int>(p.emitters.size());
  round_heading_.erase(round_heading_.begin(), round_heading_.lower_bound(p.round - 4));
  return p;
}

void FlightMission::leader_track(const LeaderTrack& track) { track_ = track; }

LeaderTrack FlightMission::track_at(int step) const {
  if (!track_) return LeaderTrack{step, 0.0, 0.0, 0.0, 0.0, 0.0};
  LeaderTrack t = *track_;
  const double elapsed = (step - t.step) * dt_;
  t.step = step;
  t.heading_rad = positioning::wrap_angle(t.heading_rad + t.turn_rate_rad_s * elapsed);
  // The speed ramps towards the commanded speed at the announced rate, step by step as the
  // airframe's limiter does.
  const double gap = t.commanded_speed_mps - t.speed_mps;
  t.speed_mps += std::clamp(gap, -t.accel_mps2 * elapsed, t.accel_mps2 * elapsed);
  return t;
}

int FlightMission::estimates(int round, const std::vector<EstimateReport>& reports) {
  const auto headings = round_heading_.find(round);
  const std::optional<double> track =
      track_ ? std::optional<double>(track_at((round - 1) * steps_per_round_).heading_rad) : std::nullopt;
  int taken = 0;
  for (const EstimateReport& r : reports) {
    if (r.kind != EstimateReport::Kind::fix || !present_.count(r.drone)) continue;
    std::optional<double> heading_to_track;
    if (headings != round_heading_.end() && track)
      if (const auto h = headings->second.find(r.drone); h != headings->second.end()) heading_to_track = h->second - *track;
    taken += controller_.on_fix(r.drone, r.fix.estimate.position, r.fix.heading_rad, heading_to_track) ? 1 : 0;
  }
  return taken;
}

std::vector<VelocityCommand> FlightMission::step(int step) {
  const LeaderTrack l = track_at(step);
  std::vector<VelocityCommand> out;
  for (int id : present_) {
    if (id == leader_) continue;
    const auto imu = imu_.find(id);
    FlightState st;
    st.own_speed_mps = imu == imu_.end() ? l.speed_mps : imu->second.speed_mps;
    st.own_heading_rad = imu == imu_.end() ? l.heading_rad : imu->second.heading_rad;
    st.leader_speed_mps = l.speed_mps;
    st.leader_heading_rad = l.heading_rad;
    st.leader_turn_rate_rad_s = l.turn_rate_rad_s;
    const FlightCommand c = controller_.step(id, st, dt_);
    out.push_back({id, c.speed_mps, c.yaw_rate_rad_s});
  }
  return out;
}

}  // namespace swarm::control
