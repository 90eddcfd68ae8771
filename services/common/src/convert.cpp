#include "swarm/dds/convert.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

namespace swarm::dds {
namespace {

constexpr std::array<std::pair<std::string_view, msg::EstimateStatus>, 12> kStatus{{
    {"ok", msg::ESTIMATE_OK},
    {"reference", msg::ESTIMATE_REFERENCE},
    {"no_measurement", msg::ESTIMATE_NO_MEASUREMENT},
    {"invalid_angle", msg::ESTIMATE_INVALID_ANGLE},
    {"invalid_input", msg::ESTIMATE_INVALID_INPUT},
    {"unknown_emitter", msg::ESTIMATE_UNKNOWN_EMITTER},
    {"too_few_emitters", msg::ESTIMATE_TOO_FEW_EMITTERS},
    {"coincident_emitters", msg::ESTIMATE_COINCIDENT_EMITTERS},
    {"degenerate_geometry", msg::ESTIMATE_DEGENERATE_GEOMETRY},
    {"no_convergence", msg::ESTIMATE_NO_CONVERGENCE},
    {"ambiguous_position", msg::ESTIMATE_AMBIGUOUS_POSITION},
    {"ambiguous_assignment", msg::ESTIMATE_AMBIGUOUS_ASSIGNMENT},
}};

}  // namespace

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

msg::DronePrior to_msg(int drone, const control::DroneBelief& b) {
  msg::DronePrior p;
  p.drone(drone);
  p.position(to_msg(b.position));
  p.cov_xx(b.covariance(0, 0));
  p.cov_xy(b.covariance(0, 1));
  p.cov_yy(b.covariance(1, 1));
  p.trusted(b.trusted);
  return p;
}

control::DroneBelief from_msg(const msg::DronePrior& p) {
  control::DroneBelief b;
  b.position = from_msg(p.position());
  b.covariance << p.cov_xx(), p.cov_xy(), p.cov_xy(), p.cov_yy();
  b.trusted = p.trusted();
  return b;
}

msg::EstimateStatus status_from_code(std::string_view code) {
  for (const auto& [name, status] : kStatus)
    if (name == code) return status;
  return msg::ESTIMATE_INVALID_INPUT;  // the network_* failures and anything new
}

std::string_view status_name(msg::EstimateStatus status) {
  for (const auto& [name, s] : kStatus)
    if (s == status) return name;
  return "unknown";
}

msg::PositionEstimate to_msg(int round, const control::DroneFix& f) {
  msg::PositionEstimate e;
  e.drone(f.estimate.drone);
  e.round(static_cast<std::uint32_t>(round));
  e.status(msg::ESTIMATE_OK);
  e.method(f.cooperative ? msg::METHOD_COOPERATIVE : f.method == positioning::Method::ml ? msg::METHOD_ML : msg::METHOD_CLOSED_FORM);
  e.confirmed(f.confirmed);
  e.position(to_msg(f.estimate.position));
  e.heading_rad(f.heading_rad.value_or(std::numeric_limits<double>::quiet_NaN()));
  e.cov_xx(f.estimate.covariance(0, 0));
  e.cov_xy(f.estimate.covariance(0, 1));
  e.cov_yy(f.estimate.covariance(1, 1));
  e.residual_rad(f.residual_rad);
  e.protection_level_m(f.estimate.protection_level_m);
  e.integrity(to_msg(f.estimate.integrity));
  for (const auto& [signal, emitter] : f.assignment) {
    msg::SignalAssignment a;
    a.signal(static_cast<std::uint32_t>(std::stoul(signal.substr(1))));
    a.emitter(emitter);
    e.assignment().push_back(a);
  }
  e.stamp_ns(now_ns());
  return e;
}

control::DroneFix from_msg(const msg::PositionEstimate& e, const control::Formation& formation) {
  control::DroneFix f;
  f.estimate.drone = e.drone();
  f.estimate.position = from_msg(e.position());
  f.estimate.covariance << e.cov_xx(), e.cov_xy(), e.cov_xy(), e.cov_yy();
  const auto slot = formation.slot(e.drone());
  f.estimate.slot_error_m = slot ? (*slot - f.estimate.position).norm() : 0.0;
  f.confirmed = e.confirmed();
  f.cooperative = e.method() == msg::METHOD_COOPERATIVE;
  f.residual_rad = e.residual_rad();
  if (!std::isnan(e.heading_rad())) f.heading_rad = e.heading_rad();
  f.estimate.protection_level_m = e.protection_level_m();
  f.estimate.integrity = from_msg(e.integrity());
  return f;
}

control::EstimateReport to_report(const msg::PositionEstimate& e, const control::Formation& formation) {
  control::EstimateReport r;
  r.drone = e.drone();
  r.round = static_cast<int>(e.round());
  r.outliers = static_cast<int>(e.outliers());
  if (e.status() == msg::ESTIMATE_OK) {
    r.kind = control::EstimateReport::Kind::fix;
    r.fix = from_msg(e, formation);
  } else if (e.status() == msg::ESTIMATE_REFERENCE) {
    r.kind = control::EstimateReport::Kind::reference;
  } else {
    r.code = std::string(status_name(e.status()));
  }
  return r;
}

std::string anonymous_source(std::uint32_t signal) { return fmt::format("s{}", signal); }

msg::DroneState to_msg(control::MemberState state) {
  switch (state) {
    case control::MemberState::ok: return msg::DRONE_OK;
    case control::MemberState::unlocated: return msg::DRONE_UNLOCATED;
    case control::MemberState::lost: return msg::DRONE_LOST;
    case control::MemberState::absent: return msg::DRONE_ABSENT;
  }
  return msg::DRONE_ABSENT;
}

msg::IntegrityState to_msg(positioning::IntegrityState state) {
  switch (state) {
    case positioning::IntegrityState::ok: return msg::INTEGRITY_OK;
    case positioning::IntegrityState::unavailable: return msg::INTEGRITY_UNAVAILABLE;
    case positioning::IntegrityState::alert: return msg::INTEGRITY_ALERT;
  }
  return msg::INTEGRITY_ALERT;
}

positioning::IntegrityState from_msg(msg::IntegrityState state) {
  switch (state) {
    case msg::INTEGRITY_OK: return positioning::IntegrityState::ok;
    case msg::INTEGRITY_UNAVAILABLE: return positioning::IntegrityState::unavailable;
    case msg::INTEGRITY_ALERT: return positioning::IntegrityState::alert;
  }
  return positioning::IntegrityState::alert;  // a value this build does not know is not acted on
}

std::string_view integrity_name(msg::IntegrityState state) { return positioning::to_string(from_msg(state)); }

std::string_view phase_name(msg::FormationPhase phase) {
  switch (phase) {
    case msg::PHASE_WAITING_FOR_DRONES: return "waiting_for_drones";
    case msg::PHASE_ADJUSTING: return "adjusting";
    case msg::PHASE_CONVERGED: return "converged";
    case msg::PHASE_FAILED: return "failed";
    case msg::PHASE_FLYING: return "flying";
    case msg::PHASE_COMPLETED: return "completed";
    case msg::PHASE_KEEPING_STATION: return "keeping_station";
  }
  return "unknown";
}

std::string_view state_name(msg::DroneState state) {
  switch (state) {
    case msg::DRONE_OK: return "ok";
    case msg::DRONE_UNLOCATED: return "unlocated";
    case msg::DRONE_LOST: return "lost";
    case msg::DRONE_ABSENT: return "absent";
  }
  return "unknown";
}

}  // namespace swarm::dds
