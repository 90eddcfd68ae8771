#include "swarm/control/flight_mission.hpp"

#include "swarm/positioning/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarm::control {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// The complementary filter on a heading: `weight` of the reading, the rest where the last heading,
// flown on, predicts it.
double blend_heading(double predicted, double reading, double weight) {
  return positioning::wrap_angle(predicted + weight * positioning::wrap_angle(reading - predicted));
}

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

int plan_steps(const scenario::FlightPlan& plan) {
  const std::vector<LegSpan> legs = leg_spans(plan);
  return legs.empty() ? 0 : legs.back().first_step + legs.back().steps;
}

int steps_per_round(const scenario::FlightPlan& plan) {
  return std::max(1, static_cast<int>(std::lround(plan.round_period_s() / plan.time_step_s())));
}

FlightMission::FlightMission(Formation formation, FlightGains gains, const scenario::FlightPlan& plan, std::string_view policy,
                             const PolicyConfig& policy_config)
    : formation_(formation),
      gains_(gains),
      controller_(formation, gains),
      policy_(make_emitter_policy(policy, formation_, policy_config)),
      dt_(plan.time_step_s()),
      steps_per_round_(control::steps_per_round(plan)),
      legs_(leg_spans(plan)),
      leader_(formation.origin_id()) {
  steps_ = plan_steps(plan);
  for (int id : formation_.ids()) present_.insert(id);
}

void FlightMission::drone_lost(int drone) {
  present_.erase(drone);
  catching_up_.erase(drone);
  controller_.drone_lost(drone);
}
void FlightMission::drone_joined(int drone) {
  if (!formation_.slot(drone) || present_.count(drone)) return;
  present_.insert(drone);
  // Its last IMU reading is from before it was lost: steered on the leader's track until a new one.
  imu_.erase(drone);
  yaw_commanded_.erase(drone);
  if (drone != leader_) catching_up_.insert(drone);
  controller_.drone_joined(drone);
}

void FlightMission::imu(int drone, int step, const ImuState& state) {
  catching_up_.erase(drone);  // the service passes the states of the step under way only
  // The heading the controller steers on: the IMU's, blended with the heading the last command turned
  // it to (a complementary filter; heading_smoothing = 1 takes the IMU as it is). The heading loop's
  // Δρ term (seed eq. (26)) turns heading noise into yaw commands: unblended, the IMU's jitter alone
  // steers a follower on its slot off it.
  ImuState smoothed = state;
  if (const auto last = imu_.find(drone); last != imu_.end() && gains_.heading_smoothing < 1.0) {
    const auto yaw = yaw_commanded_.find(drone);
    const double predicted = last->second.heading_rad + (yaw == yaw_commanded_.end() ? 0.0 : yaw->second) * dt_;
    smoothed.heading_rad = blend_heading(predicted, state.heading_rad, gains_.heading_smoothing);
  }
  imu_[drone] = smoothed;
  if (emission_step(step)) round_heading_[round_of(step)][drone] = state.heading_rad;
}

RoundPlan FlightMission::plan(int step) {
  RoundPlan p;
  p.round = round_of(step);
  for (int id : present_) {
    if (catching_up_.count(id)) continue;
    DroneBelief b;
    // Every drone where the filter has it: an emitter's position for the receivers, a receiver's own
    // prior. (With emitters at their slots, the groups the schedule alternates between are located
    // against each other's errors and chase them.)
    b.position = id == leader_ ? *formation_.slot(id) : controller_.estimate(id).value_or(*formation_.slot(id));
    b.trusted = id == leader_;
    // And how well the filter knows it: a fix located against it carries that in its protection level
    // (and is not judged by its own residual test alone, which would take the emitters as exact).
    if (!b.trusted) b.covariance = controller_.covariance(id).value_or(Eigen::Matrix2d::Zero());
    p.participants[id] = b;
  }
  // The policy chooses from these beliefs, as an adjusting mission's does from its own.
  p.emitters = policy_->select(p.round, p.participants);
  emissions_total_ += static_cast<int>(p.emitters.size());
  auto& emitters = round_emitters_[p.round];
  emitters.clear();
  for (int id : p.emitters)
    if (const auto b = p.participants.find(id); b != p.participants.end()) emitters.emplace_back(id, b->second.position);
  round_heading_.erase(round_heading_.begin(), round_heading_.lower_bound(p.round - 4));
  round_emitters_.erase(round_emitters_.begin(), round_emitters_.lower_bound(p.round - 4));
  return p;
}

void FlightMission::leader_track(const LeaderTrack& track) {
  // The announced heading is the leader's IMU: blended with where the previous announcement, flown
  // on, puts it (the same complementary filter as the followers' own headings, see imu()).
  LeaderTrack t = track;
  const bool blended = track_ && gains_.heading_smoothing < 1.0 && track.step >= track_->step;
  if (blended) t.heading_rad = blend_heading(track_at(track.step).heading_rad, track.heading_rad, gains_.heading_smoothing);
  propagate_to(track.step);
  controller_.on_announcement(blended ? gains_.heading_smoothing : 1.0);
  track_ = t;
}

LeaderTrack FlightMission::track_at(int step) const {
  if (!track_) return LeaderTrack{step, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  LeaderTrack t = *track_;
  // Never backwards, and never further than a few rounds ahead of the announcement (the formation
  // drops announcements that do not describe the step they were scheduled for).
  if (step < t.step) return t;
  t.step = std::max(t.step, step - 4 * steps_per_round_);
  // Step by step, in the order the airframe flies (sim::fly): speed, then turn rate, then heading.
  for (; t.step < step; ++t.step) {
    t.speed_mps += std::clamp(t.commanded_speed_mps - t.speed_mps, -t.accel_mps2 * dt_, t.accel_mps2 * dt_);
    if (t.turn_accel_rad_s2 > 0.0)
      t.turn_rate_rad_s += std::clamp(t.commanded_turn_rate_rad_s - t.turn_rate_rad_s, -t.turn_accel_rad_s2 * dt_, t.turn_accel_rad_s2 * dt_);
    else
      t.turn_rate_rad_s = t.commanded_turn_rate_rad_s;
    t.heading_rad = positioning::wrap_angle(t.heading_rad + t.turn_rate_rad_s * dt_);
  }
  return t;
}

FlightState FlightMission::state_at(int drone, const LeaderTrack& l) const {
  const auto imu = imu_.find(drone);
  FlightState st;
  st.own_speed_mps = imu == imu_.end() ? l.speed_mps : imu->second.speed_mps;
  st.own_heading_rad = imu == imu_.end() ? l.heading_rad : imu->second.heading_rad;
  st.leader_speed_mps = l.speed_mps;
  st.leader_heading_rad = l.heading_rad;
  st.leader_turn_rate_rad_s = l.turn_rate_rad_s;
  return st;
}

void FlightMission::propagate_to(int step) {
  if (step <= propagated_) return;
  // The IMU read at the start of `step` describes the motion of the step before it.
  const LeaderTrack l = track_at(step);
  for (int id : present_)
    if (id != leader_) controller_.propagate(id, state_at(id, l), dt_ * (step - propagated_));
  propagated_ = step;
}

int FlightMission::estimates(int round, const std::vector<EstimateReport>& reports) {
  const int step = (round - 1) * steps_per_round_;
  propagate_to(step);
  const auto headings = round_heading_.find(round);
  const std::optional<double> track = track_ ? std::optional<double>(track_at(step).heading_rad) : std::nullopt;
  std::vector<FlightController::Fix> fixes;
  for (const EstimateReport& r : reports) {
    if (r.kind != EstimateReport::Kind::fix || !present_.count(r.drone)) continue;
    // A fix whose own residual test found a fault it could not exclude is not steered on. (Its protection
    // level alone, one round of four bearings with one redundant, is above any useful alert limit; the
    // filter's innovation test is what adds the redundancy of the rounds before.)
    if (r.fix.estimate.integrity == positioning::IntegrityState::alert) continue;
    FlightController::Fix f{r.drone, r.fix.estimate.position, r.fix.estimate.covariance, r.fix.heading_rad, std::nullopt, {}};
    if (const auto e = round_emitters_.find(round); e != round_emitters_.end()) f.emitters = e->second;
    if (headings != round_heading_.end() && track)
      if (const auto h = headings->second.find(r.drone); h != headings->second.end()) f.heading_to_track_rad = h->second - *track;
    fixes.push_back(f);
  }
  return controller_.on_round(fixes);
}

std::vector<VelocityCommand> FlightMission::step(int step) {
  propagate_to(step);
  const LeaderTrack l = track_at(step);
  std::vector<VelocityCommand> out;
  for (int id : present_) {
    if (id == leader_) continue;
    const FlightCommand c = controller_.step(id, state_at(id, l));
    yaw_commanded_[id] = c.yaw_rate_rad_s;
    out.push_back({id, c.speed_mps, c.yaw_rate_rad_s});
  }
  return out;
}

}  // namespace swarm::control
