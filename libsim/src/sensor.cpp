#include "swarm/sim/sensor.hpp"

#include "swarm/control/frames.hpp"
#include "swarm/positioning/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarm::sim {

double BearingSensor::body_azimuth(const Eigen::Vector3d& at, const Eigen::Vector3d& attitude, const Eigen::Vector3d& target) {
  const Eigen::Vector3d d = control::body_from_formation(attitude.x(), attitude.y(), attitude.z()) * (target - at);
  return std::atan2(d.y(), d.x());
}

control::ReceiverMeasurement BearingSensor::measure(const Body& receiver, const std::vector<const Body*>& emitters,
                                                    std::mt19937_64& rng) const {
  control::ReceiverMeasurement m;
  m.receiver = receiver.id;
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int s = 0; s < model_.snapshots; ++s) {
    Eigen::Vector3d attitude = receiver.attitude;
    for (int k = 0; k < 3; ++k)
      if (model_.attitude_jitter_rad(k) > 0) attitude(k) += model_.attitude_jitter_rad(k) * unit(rng);
    std::vector<double> az;
    for (const Body* e : emitters) az.push_back(body_azimuth(receiver.position, attitude, e->position));
    auto noise = [&] {
      double n = model_.sigma_rad > 0 ? model_.sigma_rad * unit(rng) : 0.0;
      if (model_.outlier_fraction > 0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng) < model_.outlier_fraction)
        n += std::uniform_real_distribution<double>(-model_.outlier_rad, model_.outlier_rad)(rng);
      return n;
    };
    if (model_.model == positioning::MeasurementModel::bearings) {
      for (std::size_t i = 0; i < emitters.size(); ++i)
        m.bearings.push_back({emitters[i]->id, positioning::wrap_angle(az[i] + noise())});
    } else {
      // The contest's measurement: the unsigned angle between two emitters, each with its own noise.
      // Kept inside (0, π) as a real sensor reports it.
      constexpr double eps = 1e-9;
      for (std::size_t i = 0; i < emitters.size(); ++i)
        for (std::size_t j = i + 1; j < emitters.size(); ++j) {
          const double a = std::abs(positioning::wrap_angle(az[j] - az[i])) + noise();
          m.angles.push_back({emitters[i]->id, emitters[j]->id, std::clamp(a, eps, std::numbers::pi - eps)});
        }
    }
  }
  return m;
}

}  // namespace swarm::sim
