#include "msg_json.hpp"

#include "swarm/dds/convert.hpp"

#include <cmath>

namespace swarm::cli {
namespace {

using J = nlohmann::ordered_json;

J vec(const msg::Vec2& v) { return J{{"x", v.x()}, {"y", v.y()}}; }
J num(double v) { return std::isfinite(v) ? J(v) : J(nullptr); }  // JSON has no NaN

const char* method_name(msg::EstimateMethod m) {
  switch (m) {
    case msg::METHOD_NONE: return "none";
    case msg::METHOD_CLOSED_FORM: return "closed_form";
    case msg::METHOD_ML: return "ml";
    case msg::METHOD_COOPERATIVE: return "cooperative";
  }
  return "unknown";
}

}  // namespace

J to_json(const msg::EmitterSchedule& m) {
  J participants = J::array();
  for (const auto& p : m.participants())
    participants.push_back({{"drone", p.drone()}, {"position", vec(p.position())}, {"cov_xx", p.cov_xx()}, {"cov_xy", p.cov_xy()},
                            {"cov_yy", p.cov_yy()}, {"trusted", p.trusted()}});
  return {{"round", m.round()}, {"step", m.step()}, {"emitters", m.emitters()}, {"participants", participants}, {"stamp_ns", m.stamp_ns()}};
}

J to_json(const msg::EmitterAnnouncement& m) {
  J odo = std::isfinite(m.odometry().x()) ? vec(m.odometry()) : J(nullptr);
  J j{{"round", m.round()}, {"signal", m.signal()}, {"emitter", m.emitter()}, {"odometry", odo}, {"stamp_ns", m.stamp_ns()}};
  if (m.leads()) {
    const auto& t = m.track();
    j["track"] = {{"step", t.step()}, {"speed_mps", t.speed_mps()}, {"commanded_speed_mps", t.commanded_speed_mps()}, {"accel_mps2", t.accel_mps2()},
                  {"heading_rad", t.heading_rad()}, {"turn_rate_rad_s", t.turn_rate_rad_s()}, {"commanded_turn_rate_rad_s", t.commanded_turn_rate_rad_s()},
                  {"turn_accel_rad_s2", t.turn_accel_rad_s2()}};
  }
  return j;
}

J to_json(const msg::BearingMeasurement& m) {
  J bearings = J::array(), angles = J::array();
  for (const auto& b : m.bearings()) bearings.push_back({{"signal", b.signal()}, {"rad", num(b.rad())}});
  for (const auto& a : m.angles()) angles.push_back({{"signal_a", a.signal_a()}, {"signal_b", a.signal_b()}, {"rad", num(a.rad())}});
  return {{"receiver", m.receiver()}, {"round", m.round()}, {"bearings", bearings}, {"angles", angles}, {"sigma_rad", num(m.sigma_rad())},
          {"odometry", vec(m.odometry())}, {"stamp_ns", m.stamp_ns()}};
}

J to_json(const msg::PositionEstimate& m) {
  J assignment = J::array();
  for (const auto& a : m.assignment()) assignment.push_back({{"signal", a.signal()}, {"emitter", a.emitter()}});
  return {{"drone", m.drone()},
          {"round", m.round()},
          {"status", dds::status_name(m.status())},
          {"method", method_name(m.method())},
          {"confirmed", m.confirmed()},
          {"position", vec(m.position())},
          {"heading_rad", num(m.heading_rad())},
          {"cov_xx", m.cov_xx()},
          {"cov_xy", m.cov_xy()},
          {"cov_yy", m.cov_yy()},
          {"residual_rad", num(m.residual_rad())},
          {"assignment", assignment},
          {"outliers", m.outliers()},
          {"protection_level_m", num(m.protection_level_m())},
          {"integrity", dds::integrity_name(m.integrity())},
          {"stamp_ns", m.stamp_ns()}};
}

J to_json(const msg::MotionCommand& m) {
  return {{"drone", m.drone()},
          {"round", m.round()},
          {"kind", m.kind() == msg::COMMAND_DISPLACEMENT ? "displacement" : m.kind() == msg::COMMAND_VELOCITY ? "velocity" : "flight_plan"},
          {"displacement", vec(m.displacement())},
          {"step", m.step()},
          {"speed_mps", m.speed_mps()},
          {"yaw_rate_rad_s", m.yaw_rate_rad_s()},
          {"stamp_ns", m.stamp_ns()}};
}

J to_json(const msg::FormationStatus& m) {
  J drones = J::array();
  for (const auto& d : m.drones()) {
    J drone = {{"drone", d.drone()}, {"state", dds::state_name(d.state())}, {"estimate", vec(d.estimate())}, {"estimated_error_m", d.estimated_error_m()}};
    if (d.assessed()) {
      drone["fix"] = vec(d.fix());
      drone["protection_level_m"] = num(d.protection_level_m());
      drone["integrity"] = dds::integrity_name(d.integrity());
    }
    drones.push_back(std::move(drone));
  }
  return {{"round", m.round()},
          {"phase", dds::phase_name(m.phase())},
          {"emitters", m.emitters()},
          {"drones", drones},
          {"max_estimated_error_m", m.max_estimated_error_m()},
          {"emissions_total", m.emissions_total()},
          {"unlocated", m.unlocated()},
          {"cooperative", m.cooperative()},
          {"converged", m.converged()},
          {"outliers", m.outliers()},
          {"alerts", m.alerts()},
          {"unavailable", m.unavailable()},
          {"reacquired", m.reacquired()},
          {"stamp_ns", m.stamp_ns()}};
}

J to_json(const msg::GroundTruth& m) {
  return {{"drone", m.drone()}, {"round", m.round()}, {"step", m.step()}, {"emitting", m.emitting()}, {"signal", m.signal()}, {"x", m.x()},
          {"y", m.y()},         {"z", m.z()},         {"roll", m.roll()},         {"pitch", m.pitch()},   {"yaw", m.yaw()},
          {"stamp_ns", m.stamp_ns()}};
}

J to_json(const msg::PositionEstimates& m) {
  J estimates = J::array();
  for (const auto& e : m.estimates()) estimates.push_back(to_json(e));
  J j{{"round", m.round()}, {"estimates", estimates}, {"stamp_ns", m.stamp_ns()}};
  if (m.round() == 0) {
    j["muster_stamp_ns"] = m.muster_stamp_ns();
    j["scheduled_round"] = m.scheduled_round();
  }
  return j;
}

J to_json(const msg::MotionCommands& m) {
  J commands = J::array();
  for (const auto& c : m.commands()) commands.push_back(to_json(c));
  return {{"round", m.round()}, {"step", m.step()}, {"commands", commands}, {"stamp_ns", m.stamp_ns()}};
}

J to_json(const msg::ImuState& m) {
  return {{"drone", m.drone()}, {"step", m.step()}, {"speed_mps", m.speed_mps()}, {"heading_rad", m.heading_rad()}, {"stamp_ns", m.stamp_ns()}};
}

}  // namespace swarm::cli
