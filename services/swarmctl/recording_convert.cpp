#include "recording_convert.hpp"

namespace swarm::cli {
namespace {

void put(recording::Vec2* p, const msg::Vec2& v) {
  p->set_x(v.x());
  p->set_y(v.y());
}
msg::Vec2 get(const recording::Vec2& p) {
  msg::Vec2 v;
  v.x(p.x());
  v.y(p.y());
  return v;
}
// IDL sequences are bounded; a recording could hold more than they take (a hand-made file): the
// excess is dropped rather than overflowing the DDS sample.
template <class Seq, class Repeated, class F>
void fill(Seq& out, const Repeated& in, std::size_t bound, F convert) {
  out.clear();
  for (const auto& x : in) {
    if (out.size() >= bound) break;
    out.push_back(convert(x));
  }
}
const auto same = [](auto x) { return x; };

}  // namespace

recording::EmitterSchedule to_proto(const msg::EmitterSchedule& m) {
  recording::EmitterSchedule p;
  p.set_round(m.round());
  p.set_step(m.step());
  for (auto e : m.emitters()) p.add_emitters(e);
  for (const auto& d : m.participants()) {
    auto* q = p.add_participants();
    q->set_drone(d.drone());
    put(q->mutable_position(), d.position());
    q->set_cov_xx(d.cov_xx());
    q->set_cov_xy(d.cov_xy());
    q->set_cov_yy(d.cov_yy());
    q->set_trusted(d.trusted());
  }
  p.set_stamp_ns(m.stamp_ns());
  return p;
}

msg::EmitterSchedule from_proto(const recording::EmitterSchedule& p) {
  msg::EmitterSchedule m;
  m.round(p.round());
  m.step(p.step());
  fill(m.emitters(), p.emitters(), msg::MAX_SIGNALS, same);
  fill(m.participants(), p.participants(), msg::MAX_DRONES, [](const recording::DronePrior& q) {
    msg::DronePrior d;
    d.drone(q.drone());
    d.position(get(q.position()));
    d.cov_xx(q.cov_xx());
    d.cov_xy(q.cov_xy());
    d.cov_yy(q.cov_yy());
    d.trusted(q.trusted());
    return d;
  });
  m.stamp_ns(p.stamp_ns());
  return m;
}

recording::EmitterAnnouncement to_proto(const msg::EmitterAnnouncement& m) {
  recording::EmitterAnnouncement p;
  p.set_round(m.round());
  p.set_signal(m.signal());
  p.set_emitter(m.emitter());
  put(p.mutable_odometry(), m.odometry());
  p.set_leads(m.leads());
  auto* t = p.mutable_track();
  t->set_step(m.track().step());
  t->set_speed_mps(m.track().speed_mps());
  t->set_commanded_speed_mps(m.track().commanded_speed_mps());
  t->set_accel_mps2(m.track().accel_mps2());
  t->set_heading_rad(m.track().heading_rad());
  t->set_turn_rate_rad_s(m.track().turn_rate_rad_s());
  t->set_commanded_turn_rate_rad_s(m.track().commanded_turn_rate_rad_s());
  t->set_turn_accel_rad_s2(m.track().turn_accel_rad_s2());
  p.set_stamp_ns(m.stamp_ns());
  return p;
}

msg::EmitterAnnouncement from_proto(const recording::EmitterAnnouncement& p) {
  msg::EmitterAnnouncement m;
  m.round(p.round());
  m.signal(p.signal());
  m.emitter(p.emitter());
  m.odometry(get(p.odometry()));
  m.leads(p.leads());
  m.track().step(p.track().step());
  m.track().speed_mps(p.track().speed_mps());
  m.track().commanded_speed_mps(p.track().commanded_speed_mps());
  m.track().accel_mps2(p.track().accel_mps2());
  m.track().heading_rad(p.track().heading_rad());
  m.track().turn_rate_rad_s(p.track().turn_rate_rad_s());
  m.track().commanded_turn_rate_rad_s(p.track().commanded_turn_rate_rad_s());
  m.track().turn_accel_rad_s2(p.track().turn_accel_rad_s2());
  m.stamp_ns(p.stamp_ns());
  return m;
}

recording::BearingMeasurement to_proto(const msg::BearingMeasurement& m) {
  recording::BearingMeasurement p;
  p.set_receiver(m.receiver());
  p.set_round(m.round());
  for (const auto& b : m.bearings()) {
    auto* q = p.add_bearings();
    q->set_signal(b.signal());
    q->set_rad(b.rad());
  }
  for (const auto& a : m.angles()) {
    auto* q = p.add_angles();
    q->set_signal_a(a.signal_a());
    q->set_signal_b(a.signal_b());
    q->set_rad(a.rad());
  }
  p.set_sigma_rad(m.sigma_rad());
  put(p.mutable_odometry(), m.odometry());
  p.set_stamp_ns(m.stamp_ns());
  return p;
}

msg::BearingMeasurement from_proto(const recording::BearingMeasurement& p) {
  msg::BearingMeasurement m;
  m.receiver(p.receiver());
  m.round(p.round());
  fill(m.bearings(), p.bearings(), msg::MAX_MEASUREMENTS, [](const recording::SignalBearing& q) {
    msg::SignalBearing b;
    b.signal(q.signal());
    b.rad(q.rad());
    return b;
  });
  fill(m.angles(), p.angles(), msg::MAX_MEASUREMENTS, [](const recording::SignalPairAngle& q) {
    msg::SignalPairAngle a;
    a.signal_a(q.signal_a());
    a.signal_b(q.signal_b());
    a.rad(q.rad());
    return a;
  });
  m.sigma_rad(p.sigma_rad());
  m.odometry(get(p.odometry()));
  m.stamp_ns(p.stamp_ns());
  return m;
}

recording::PositionEstimate to_proto(const msg::PositionEstimate& m) {
  recording::PositionEstimate p;
  p.set_drone(m.drone());
  p.set_round(m.round());
  p.set_status(static_cast<recording::EstimateStatus>(m.status()));
  p.set_method(static_cast<recording::EstimateMethod>(m.method()));
  p.set_confirmed(m.confirmed());
  put(p.mutable_position(), m.position());
  p.set_heading_rad(m.heading_rad());
  p.set_cov_xx(m.cov_xx());
  p.set_cov_xy(m.cov_xy());
  p.set_cov_yy(m.cov_yy());
  p.set_residual_rad(m.residual_rad());
  p.set_outliers(m.outliers());
  p.set_protection_level_m(m.protection_level_m());
  p.set_integrity(static_cast<recording::IntegrityState>(m.integrity()));
  for (const auto& a : m.assignment()) {
    auto* q = p.add_assignment();
    q->set_signal(a.signal());
    q->set_emitter(a.emitter());
  }
  p.set_stamp_ns(m.stamp_ns());
  return p;
}

msg::PositionEstimate from_proto(const recording::PositionEstimate& p) {
  msg::PositionEstimate m;
  m.drone(p.drone());
  m.round(p.round());
  m.status(static_cast<msg::EstimateStatus>(p.status()));
  m.method(static_cast<msg::EstimateMethod>(p.method()));
  m.confirmed(p.confirmed());
  m.position(get(p.position()));
  m.heading_rad(p.heading_rad());
  m.cov_xx(p.cov_xx());
  m.cov_xy(p.cov_xy());
  m.cov_yy(p.cov_yy());
  m.residual_rad(p.residual_rad());
  m.outliers(p.outliers());
  m.protection_level_m(p.protection_level_m());
  m.integrity(static_cast<msg::IntegrityState>(p.integrity()));
  fill(m.assignment(), p.assignment(), msg::MAX_SIGNALS, [](const recording::SignalAssignment& q) {
    msg::SignalAssignment a;
    a.signal(q.signal());
    a.emitter(q.emitter());
    return a;
  });
  m.stamp_ns(p.stamp_ns());
  return m;
}

recording::MotionCommand to_proto(const msg::MotionCommand& m) {
  recording::MotionCommand p;
  p.set_drone(m.drone());
  p.set_round(m.round());
  p.set_kind(static_cast<recording::CommandKind>(m.kind()));
  put(p.mutable_displacement(), m.displacement());
  p.set_step(m.step());
  p.set_speed_mps(m.speed_mps());
  p.set_yaw_rate_rad_s(m.yaw_rate_rad_s());
  p.set_stamp_ns(m.stamp_ns());
  return p;
}

msg::MotionCommand from_proto(const recording::MotionCommand& p) {
  msg::MotionCommand m;
  m.drone(p.drone());
  m.round(p.round());
  m.kind(static_cast<msg::CommandKind>(p.kind()));
  m.displacement(get(p.displacement()));
  m.step(p.step());
  m.speed_mps(p.speed_mps());
  m.yaw_rate_rad_s(p.yaw_rate_rad_s());
  m.stamp_ns(p.stamp_ns());
  return m;
}

recording::FormationStatus to_proto(const msg::FormationStatus& m) {
  recording::FormationStatus p;
  p.set_round(m.round());
  p.set_phase(static_cast<recording::FormationPhase>(m.phase()));
  for (auto e : m.emitters()) p.add_emitters(e);
  for (const auto& d : m.drones()) {
    auto* q = p.add_drones();
    q->set_drone(d.drone());
    q->set_state(static_cast<recording::DroneState>(d.state()));
    put(q->mutable_estimate(), d.estimate());
    q->set_estimated_error_m(d.estimated_error_m());
    q->set_assessed(d.assessed());
    put(q->mutable_fix(), d.fix());
    q->set_protection_level_m(d.protection_level_m());
    q->set_integrity(static_cast<recording::IntegrityState>(d.integrity()));
  }
  p.set_max_estimated_error_m(m.max_estimated_error_m());
  p.set_emissions_total(m.emissions_total());
  p.set_unlocated(m.unlocated());
  p.set_cooperative(m.cooperative());
  p.set_converged(m.converged());
  p.set_outliers(m.outliers());
  p.set_alerts(m.alerts());
  p.set_unavailable(m.unavailable());
  for (auto id : m.reacquired()) p.add_reacquired(id);
  p.set_stamp_ns(m.stamp_ns());
  return p;
}

msg::FormationStatus from_proto(const recording::FormationStatus& p) {
  msg::FormationStatus m;
  m.round(p.round());
  m.phase(static_cast<msg::FormationPhase>(p.phase()));
  fill(m.emitters(), p.emitters(), msg::MAX_SIGNALS, same);
  fill(m.drones(), p.drones(), msg::MAX_DRONES, [](const recording::DroneStatus& q) {
    msg::DroneStatus d;
    d.drone(q.drone());
    d.state(static_cast<msg::DroneState>(q.state()));
    d.estimate(get(q.estimate()));
    d.estimated_error_m(q.estimated_error_m());
    d.assessed(q.assessed());
    d.fix(get(q.fix()));
    d.protection_level_m(q.protection_level_m());
    d.integrity(static_cast<msg::IntegrityState>(q.integrity()));
    return d;
  });
  m.max_estimated_error_m(p.max_estimated_error_m());
  m.emissions_total(p.emissions_total());
  m.unlocated(p.unlocated());
  m.cooperative(p.cooperative());
  m.converged(p.converged());
  m.outliers(p.outliers());
  m.alerts(p.alerts());
  m.unavailable(p.unavailable());
  fill(m.reacquired(), p.reacquired(), msg::MAX_DRONES, same);
  m.stamp_ns(p.stamp_ns());
  return m;
}

recording::GroundTruth to_proto(const msg::GroundTruth& m) {
  recording::GroundTruth p;
  p.set_drone(m.drone());
  p.set_round(m.round());
  p.set_emitting(m.emitting());
  p.set_signal(m.signal());
  p.set_x(m.x());
  p.set_y(m.y());
  p.set_z(m.z());
  p.set_roll(m.roll());
  p.set_pitch(m.pitch());
  p.set_yaw(m.yaw());
  p.set_step(m.step());
  p.set_stamp_ns(m.stamp_ns());
  return p;
}

msg::GroundTruth from_proto(const recording::GroundTruth& p) {
  msg::GroundTruth m;
  m.drone(p.drone());
  m.round(p.round());
  m.emitting(p.emitting());
  m.signal(p.signal());
  m.x(p.x());
  m.y(p.y());
  m.z(p.z());
  m.roll(p.roll());
  m.pitch(p.pitch());
  m.yaw(p.yaw());
  m.step(p.step());
  m.stamp_ns(p.stamp_ns());
  return m;
}

recording::ImuState to_proto(const msg::ImuState& m) {
  recording::ImuState p;
  p.set_drone(m.drone());
  p.set_step(m.step());
  p.set_speed_mps(m.speed_mps());
  p.set_heading_rad(m.heading_rad());
  p.set_stamp_ns(m.stamp_ns());
  return p;
}

msg::ImuState from_proto(const recording::ImuState& p) {
  msg::ImuState m;
  m.drone(p.drone());
  m.step(p.step());
  m.speed_mps(p.speed_mps());
  m.heading_rad(p.heading_rad());
  m.stamp_ns(p.stamp_ns());
  return m;
}

recording::MotionCommands to_proto(const msg::MotionCommands& m) {
  recording::MotionCommands p;
  p.set_round(m.round());
  p.set_step(m.step());
  for (const auto& c : m.commands()) *p.add_commands() = to_proto(c);
  p.set_stamp_ns(m.stamp_ns());
  return p;
}

msg::MotionCommands from_proto(const recording::MotionCommands& p) {
  msg::MotionCommands m;
  m.round(p.round());
  m.step(p.step());
  for (const auto& c : p.commands()) m.commands().push_back(from_proto(c));
  m.stamp_ns(p.stamp_ns());
  return m;
}

recording::PositionEstimates to_proto(const msg::PositionEstimates& m) {
  recording::PositionEstimates p;
  p.set_round(m.round());
  for (const auto& e : m.estimates()) *p.add_estimates() = to_proto(e);
  p.set_stamp_ns(m.stamp_ns());
  p.set_muster_stamp_ns(m.muster_stamp_ns());
  p.set_scheduled_round(m.scheduled_round());
  return p;
}

msg::PositionEstimates from_proto(const recording::PositionEstimates& p) {
  msg::PositionEstimates m;
  m.round(p.round());
  for (const auto& e : p.estimates()) m.estimates().push_back(from_proto(e));
  m.stamp_ns(p.stamp_ns());
  m.muster_stamp_ns(p.muster_stamp_ns());
  m.scheduled_round(p.scheduled_round());
  return m;
}

}  // namespace swarm::cli
