#pragma once
// The simulated direction-finding sensor: body-frame bearings to the round's emitters computed from
// the true 3-D geometry, disturbed by the attitude jitter (the seed's reason for correction) and
// Gaussian noise. A BearingSource (the DDS drone agent's interface) wraps it or a real antenna.

#include "swarm/control/measurements.hpp"
#include "swarm/positioning/measurement.hpp"
#include "swarm/sim/body.hpp"

#include <random>
#include <vector>

namespace swarm::sim {

struct SensorModel {
  positioning::MeasurementModel model = positioning::MeasurementModel::pair_angles;
  double sigma_rad = 0.0;                                       // per bearing / per pair angle
  Eigen::Vector3d attitude_jitter_rad = Eigen::Vector3d::Zero();  // σ of roll, pitch, yaw
  int snapshots = 1;                                            // measurements per emission
  double outlier_fraction = 0.0;  // of bearings / pair angles, off by uniform ±outlier_rad
  double outlier_rad = 0.0;
};

class BearingSensor {
 public:
  explicit BearingSensor(SensorModel model) : model_(model) {}

  // What `receiver` measures of `emitters` this round.
  control::ReceiverMeasurement measure(const Body& receiver, const std::vector<const Body*>& emitters,
                                       std::mt19937_64& rng) const;

  // The azimuth of `target` in the body frame of a receiver at `at` with attitude (roll, pitch, yaw),
  // using the body-from-formation rotation of seed eq. (18).
  static double body_azimuth(const Eigen::Vector3d& at, const Eigen::Vector3d& attitude, const Eigen::Vector3d& target);

 private:
  SensorModel model_;
};

}  // namespace swarm::sim
