#include "measurement_check.hpp"

#include "swarm/dds/schedule.hpp"
#include "swarm/positioning/locate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace swarm::positioning_service {
namespace {

bool finite(const msg::Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

}  // namespace

std::optional<std::pair<std::string, std::string>> check_measurement(const msg::BearingMeasurement& m, const control::Formation& formation,
                                                                     positioning::MeasurementModel model, const MeasurementContext& c) {
  using R = std::pair<std::string, std::string>;
  const int round = static_cast<int>(m.round());
  if (!formation.slot(m.receiver())) return R{"unknown_receiver", fmt::format("drone {} is not in the formation", m.receiver())};
  if (round <= c.last_done) return R{"stale_round", fmt::format("round {} is already estimated (latest {})", round, c.last_done)};
  if (c.joined && round > c.last_scheduled + c.max_rounds_ahead)
    return R{"future_round", fmt::format("round {} is not scheduled (latest {})", round, c.last_scheduled)};
  if (m.bearings().empty() == m.angles().empty()) return R{"malformed", "exactly one of bearings and angles must be filled"};
  const bool bearings = !m.bearings().empty();
  if (bearings != (model == positioning::MeasurementModel::bearings))
    return R{"wrong_model", fmt::format("{} given, the formation's sensors measure {}", bearings ? "bearings" : "pair angles",
                                        bearings ? "pair angles" : "bearings")};
  for (const auto& b : m.bearings())
    if (!std::isfinite(b.rad()) || std::abs(b.rad()) > 2.0 * std::numbers::pi)
      return R{"invalid_angle", fmt::format("bearing {} of signal {}", b.rad(), b.signal())};
  for (const auto& a : m.angles()) {
    if (!std::isfinite(a.rad()) || a.rad() <= 0.0 || a.rad() >= std::numbers::pi)
      return R{"invalid_angle", fmt::format("pair angle {} of signals {},{} outside (0, pi)", a.rad(), a.signal_a(), a.signal_b())};
    if (a.signal_a() == a.signal_b()) return R{"malformed", fmt::format("pair angle of signal {} with itself", a.signal_a())};
  }
  if (!finite(m.odometry())) return R{"invalid_odometry", "odometry is not finite"};
  if (!(m.sigma_rad() >= 0.0 && m.sigma_rad() <= positioning::kMaxSigmaRad))
    return R{"malformed", fmt::format("sigma_rad {} is not in [0, {}]", m.sigma_rad(), positioning::kMaxSigmaRad)};
  if (c.duplicate) return R{"duplicate", "a measurement of this receiver and round is already accepted"};
  if (c.schedule && (!dds::find_participant(*c.schedule, m.receiver()) || dds::emits(*c.schedule, m.receiver())))
    return R{"not_a_listener", fmt::format("drone {} is not listening in round {}", m.receiver(), round)};
  return std::nullopt;
}


}  // namespace swarm::positioning_service
