#include "simulated_drone.hpp"

#include "swarm/control/scenario_config.hpp"
#include "swarm/dds/convert.hpp"
#include "swarm/sim/mission.hpp"

#include <algorithm>
#include <numbers>

namespace swarm::drone {

SimulatedSky::SimulatedSky(dds::Participant& participant, std::function<void()> on_signal) {
  truth_.emplace(participant.writer(dds::kGroundTruth));
  emission_.emplace(participant.writer(dds::kEmission));
  // The signals only (sim/emission), not everyone's per-step pose on sim/ground_truth.
  participant.reader(dds::kEmission, [this, on_signal](const msg::GroundTruth& g, const auto&) {
    sim::Body b;
    b.id = g.drone();
    b.position = Eigen::Vector3d(g.x(), g.y(), g.z());
    b.attitude = Eigen::Vector3d(g.roll(), g.pitch(), g.yaw());
    {
      std::lock_guard lock(mutex_);
      rounds_[static_cast<int>(g.round())][g.signal()] = b;
    }
    if (on_signal) on_signal();
  });
}

void SimulatedSky::flush() {
  truth_->wait_acknowledged(std::chrono::milliseconds(1000));
  emission_->wait_acknowledged(std::chrono::milliseconds(1000));
}

void SimulatedSky::publish(const msg::GroundTruth& g) { truth_->write(g); }
void SimulatedSky::emit(const msg::GroundTruth& g) { emission_->write(g); }

std::vector<std::pair<std::uint32_t, sim::Body>> SimulatedSky::signals(int round) const {
  std::lock_guard lock(mutex_);
  const auto it = rounds_.find(round);
  if (it == rounds_.end()) return {};
  return {it->second.begin(), it->second.end()};
}

void SimulatedSky::forget_before(int round) {
  std::lock_guard lock(mutex_);
  rounds_.erase(rounds_.begin(), rounds_.lower_bound(round));
}

SimulatedDrone::SimulatedDrone(const scenario::Scenario& s, int id, std::uint64_t seed, SimulatedSky& sky)
    : id_(id),
      sensing_(sim::sensor_model(s)),
      sensor_(sensing_),
      limits_(sim::kinematic_limits(s.mission())),
      leader_limits_(sim::leader_limits(s.mission())),
      round_duration_s_(s.mission().kinematics().round_duration_s()),
      seed_(seed),
      sensor_rng_(sim::sensor_stream(seed, id)),
      imu_rng_(sim::imu_stream(seed, id)),
      sky_(sky) {
  const control::Formation formation = control::formation_from_spec(s.mission().formation());
  leader_ = id == formation.origin_id();
  // The references define the frame: drift is relative to them (as in the offline mission).
  const std::vector<int> refs = control::trusted_references(s.mission(), formation);
  if (std::find(refs.begin(), refs.end(), id) == refs.end()) drift_m_ = s.mission().noise().drift_m();
  const bool flying = s.mission().has_flight_plan();
  if (flying) {
    legs_ = control::leg_spans(s.mission().flight_plan());
    dt_s_ = s.mission().flight_plan().time_step_s();
  }
  // As the offline missions: positions from the scenario; adjusting, headings from one generator
  // drawn in drone order; flying, everyone along +x at the first leg's speed.
  std::mt19937_64 headings(seed);
  std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
  for (const auto& [other, p] : sim::initial_positions(s, formation, seed)) {
    const double yaw = heading(headings);
    if (other != id) continue;
    body_.id = id;
    body_.position = Eigen::Vector3d(p.x(), p.y(), s.mission().kinematics().altitude_m());
    body_.attitude.z() = flying ? 0.0 : yaw;
    if (flying) body_.speed_mps = s.mission().flight_plan().leg(0).speed_mps();
  }
}

std::vector<std::uint32_t> SimulatedDrone::heard(int round) const {
  std::vector<std::uint32_t> out;
  for (const auto& [signal, body] : sky_.signals(round)) out.push_back(signal);
  return out;
}

control::ReceiverMeasurement SimulatedDrone::measure(int round) {
  sky_.forget_before(round - 2);
  // In the order of the emitters' numbers (the simulator's own knowledge), as the offline missions
  // measure, so both draw the same noise for the same emitter.
  auto heard = sky_.signals(round);
  std::sort(heard.begin(), heard.end(), [](const auto& a, const auto& b) { return a.second.id < b.second.id; });
  std::vector<sim::Body> bodies;
  for (auto& [signal, b] : heard) {
    b.id = static_cast<int>(signal);  // the sensor names what it hears by signal
    bodies.push_back(b);
  }
  std::vector<const sim::Body*> emitters;
  for (const sim::Body& b : bodies) emitters.push_back(&b);
  control::ReceiverMeasurement m = sensor_.measure(body_, emitters, sensor_rng_);
  m.receiver = id_;
  return m;
}

msg::GroundTruth SimulatedDrone::truth(int round, int step) const {
  msg::GroundTruth g;
  g.drone(id_);
  g.round(static_cast<std::uint32_t>(round));
  g.step(static_cast<std::uint32_t>(step));
  g.x(body_.position.x());
  g.y(body_.position.y());
  g.z(body_.position.z());
  g.roll(body_.attitude.x());
  g.pitch(body_.attitude.y());
  g.yaw(body_.attitude.z());
  g.stamp_ns(dds::now_ns());
  return g;
}

void SimulatedDrone::publish_pose(int round, int step) { sky_.publish(truth(round, step)); }

void SimulatedDrone::transmit(int round, int step, std::uint32_t signal) {
  sky_.forget_before(round - 2);  // an emitter that never listens (the leader) forgets here
  // The simulated signal itself: the emitter's true pose.
  msg::GroundTruth g = truth(round, step);
  g.emitting(true);
  g.signal(signal);
  sky_.emit(g);
}

positioning::Vec2 SimulatedDrone::move_by(int round, const positioning::Vec2& d) {
  const Eigen::Vector3d from = body_.position;
  body_.position = sim::move_towards(from, from + Eigen::Vector3d(d.x(), d.y(), 0.0), round_duration_s_, limits_);
  // Noise-free dead reckoning: what the airframe flew.
  const positioning::Vec2 flown = (body_.position - from).head<2>();
  odometry_ += flown;
  publish_pose(round, 0);  // for scoring outside the estimator
  return flown;
}

void SimulatedDrone::period_began(int round) {
  if (round <= drifted_to_) return;
  if (drift_m_ > 0.0)
    for (int period = drifted_to_ + 1; period <= round; ++period) body_.position.head<2>() += sim::drift_step(drift_m_, seed_, id_, period);
  drifted_to_ = round;
}

void SimulatedDrone::fly(int step, double speed_mps, double yaw_rate_rad_s) {
  sim::fly(body_, speed_mps, yaw_rate_rad_s, dt_s_, limits_);
  publish_pose(0, step + 1);
}

void SimulatedDrone::fly_plan(int step) {
  if (!legs_.empty()) sim::fly_leader(body_, sim::leg_at(legs_, step), dt_s_, limits_, leader_limits_);
  publish_pose(0, step + 1);
}

Imu SimulatedDrone::imu() {
  const control::ImuState s = sim::read_imu(body_, sensing_.attitude_jitter_rad.z(), imu_rng_);
  return {s.speed_mps, s.heading_rad};
}

std::optional<Track> SimulatedDrone::track(int step, const Imu& reading) const {
  if (!leader_ || legs_.empty()) return std::nullopt;
  const control::LeaderTrack t = sim::leader_track(step, body_, {reading.speed_mps, reading.heading_rad}, sim::leg_at(legs_, step), leader_limits_);
  return Track{t.speed_mps, t.commanded_speed_mps, t.accel_mps2, t.heading_rad, t.turn_rate_rad_s, t.commanded_turn_rate_rad_s, t.turn_accel_rad_s2};
}

std::map<std::string, double> SimulatedDrone::remember() const {
  return {{"x", body_.position.x()},       {"y", body_.position.y()},         {"z", body_.position.z()},
          {"roll", body_.attitude.x()},    {"pitch", body_.attitude.y()},     {"yaw", body_.attitude.z()},
          {"speed_mps", body_.speed_mps},  {"turn_rate_rad_s", body_.turn_rate_rad_s}, {"vx", body_.velocity.x()}, {"vy", body_.velocity.y()}, {"vz", body_.velocity.z()},
          {"odometry_x", odometry_.x()},   {"odometry_y", odometry_.y()},     {"generation", generation_},
          {"drifted_to", drifted_to_}};
}

void SimulatedDrone::recall(const std::map<std::string, double>& m) {
  auto get = [&](const char* key, double fallback) {
    const auto it = m.find(key);
    return it == m.end() ? fallback : it->second;
  };
  body_.position = {get("x", body_.position.x()), get("y", body_.position.y()), get("z", body_.position.z())};
  body_.attitude = {get("roll", body_.attitude.x()), get("pitch", body_.attitude.y()), get("yaw", body_.attitude.z())};
  body_.speed_mps = get("speed_mps", body_.speed_mps);
  body_.turn_rate_rad_s = get("turn_rate_rad_s", body_.turn_rate_rad_s);
  body_.velocity = {get("vx", body_.velocity.x()), get("vy", body_.velocity.y()), get("vz", body_.velocity.z())};
  odometry_ = {get("odometry_x", 0.0), get("odometry_y", 0.0)};
  drifted_to_ = static_cast<int>(get("drifted_to", drifted_to_));
  // Not the first life's draws again: the same seed, a stream of its own per generation.
  generation_ = static_cast<int>(get("generation", 0.0)) + 1;
  const std::uint64_t reseed = seed_ + 0xd1b54a32d192ed03ULL * static_cast<std::uint64_t>(generation_);
  sensor_rng_ = sim::sensor_stream(reseed, id_);
  imu_rng_ = sim::imu_stream(reseed, id_);
}

}  // namespace swarm::drone
