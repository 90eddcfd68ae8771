#pragma once
// Cooperative positioning: one joint maximum-likelihood fix of every receiver of a round *and* of the
// emitters whose positions are only believed, anchored on the trusted emitters (FY00, FY01).
//
// A receiver alone must take the emitters' believed positions as exact, so an emitter that is 10 m off
// biases every receiver. Jointly, each untrusted emitter is seen by every receiver (three or more
// angles each), so the round's measurements determine it, and the trusted anchors fix the rotation
// and scale that angles cannot observe. Solved by Levenberg-Marquardt with the receivers eliminated
// by a Schur complement (the bundle-adjustment structure): cost is linear in the number of receivers.

#include "swarm/positioning/error.hpp"
#include "swarm/positioning/ml.hpp"
#include "swarm/positioning/problem.hpp"

#include <Eigen/Core>
#include <vector>

namespace swarm::positioning {

struct NetworkReceiver {
  std::vector<IndexedAngle> angles;      // indices into NetworkProblem::emitters
  std::vector<IndexedBearing> bearings;
  Vec2 start = Vec2::Zero();             // initial estimate, e.g. its own locate() fix
};

struct NetworkProblem {
  MeasurementModel model = MeasurementModel::pair_angles;
  std::vector<Vec2> emitters;        // believed positions: the start for free ones, exact for anchors
  std::vector<bool> anchored;        // per emitter: true = trusted, held fixed
  std::vector<NetworkReceiver> receivers;
  double sigma_rad = 1.7453292519943295e-3;
};

struct NetworkSolution {
  std::vector<Vec2> receivers;
  std::vector<double> headings;               // bearings only
  std::vector<Eigen::Matrix2d> receiver_covariance;
  std::vector<Vec2> emitters;                 // anchors unchanged
  std::vector<Eigen::Matrix2d> emitter_covariance;  // zero for anchors
  double sum_squared = 0.0;                   // rad²
  int iterations = 0;
  bool converged = false;
};

Result<NetworkSolution> solve_network(const NetworkProblem& problem, const MlOptions& options = {});

}  // namespace swarm::positioning
