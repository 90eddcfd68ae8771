#pragma once
// Position-free fault detection and exclusion on one receiver's pair angles.
//
// k emitters seen from one receiver are k directions, k − 1 of them free relative to the first; their
// C(k, 2) unsigned pair angles therefore carry C(k, 2) − (k − 1) parity relations that hold wherever
// the receiver and the emitters are (for four emitters, 3 of the 6 angles are redundant). A gross
// error on one angle breaks them however wrong the believed geometry is, so the test cannot be masked
// by an emitter that is not where it was believed, which is what defeats a gate on the joint
// solution's residuals. The directions are fitted by Gauss-Newton from a guess (the believed
// geometry's); the residual statistic is χ²(C(k,2) − (k − 1)) fault-free. On failure every subset of
// up to `max_excluded` angles that leaves at least one parity relation is tried, fewest first, the
// passing one with the smallest statistic kept (leave-k-out exclusion, Brown 1992).

#include "swarm/positioning/problem.hpp"

#include <vector>

namespace swarm::positioning {

struct ParityScreen {
  std::vector<int> excluded;  // indices into the angles, ascending
  bool consistent = true;     // the retained angles pass the test (false: a fault detected, not excluded)
  double statistic = 0.0;     // Σ (r/σ)² of the retained angles at their fit
  int dof = 0;                // parity relations of the retained angles
};

// `directions` holds a guess of each emitter's direction from the receiver (rad, indexed like the
// angles' emitters); `sigma_rad` the noise of one angle; `p_fa` the test's false-alarm probability.
ParityScreen screen_pair_angles(const std::vector<IndexedAngle>& angles, const std::vector<double>& directions, double sigma_rad,
                                double p_fa = 1e-3, int max_excluded = 2);

}  // namespace swarm::positioning
