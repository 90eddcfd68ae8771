#pragma once
// libpositioning's front door: one receiver, one round of measurements, one fix.
//
//   validate  →  closed-form candidates  →  ML refinement of each  →  consistency gate (χ²)
//             →  prior  →  fix, or a typed error when the answer is not unique.
//
// With anonymous signals every assignment of signals to candidate slots is solved the same way and
// the best is returned with the runner-up and the margin between them.

#include "swarm/positioning/closed_form.hpp"
#include "swarm/positioning/error.hpp"
#include "swarm/positioning/measurement.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace swarm::positioning {

// The largest values a request may carry (compile_request says which one a request broke). Beyond
// 0.4 rad (23°) of bearing noise the CRLB's linearisation means nothing, and 1e7 m (ten thousand
// kilometres) is past any formation: the limits keep σ² and coordinate squares far from overflow.
inline constexpr double kMaxSigmaRad = 0.4;
inline constexpr double kMaxCoordinateM = 1e7;

struct LocateOptions {
  ClosedFormKind closed_form = ClosedFormKind::inversion;
  bool refine = true;                    // false: stop at the closed form
  int max_iterations = 50;               // Levenberg-Marquardt
  double default_sigma_rad = 1.7453292519943295e-3;  // 0.1°: noise assumed when the request gives none
  double gate_probability = 0.999;       // χ² gate: a hypothesis "fits" below this quantile
  double candidate_gate_factor = 25.0;   // closed-form candidates above factor·gate are not refined
  double min_emitter_distance_m = 1.0;   // fits closer than this to an emitter are rejected
  std::size_t max_assignments = 200000;  // refuse to enumerate more anonymous assignments than this
};

struct LocateRequest {
  std::vector<Emitter> emitters;    // known emitters, believed positions
  std::vector<PairAngle> angles;    // either pair angles ...
  std::vector<Bearing> bearings;    // ... or bearings
  std::vector<Emitter> candidates;  // slots the anonymous signals may occupy
  std::optional<Prior> prior;
  std::optional<double> sigma_rad;  // measurement noise; enables the CRLB in the fix
  LocateOptions options;
};

enum class Method { closed_form, ml };
std::string_view to_string(Method method);

using Assignment = std::map<std::string, EmitterId>;  // anonymous signal → emitter number

// A competing explanation of the same measurements.
struct Alternative {
  Assignment assignment;
  Vec2 position = Vec2::Zero();
  double residual_rad = 0.0;
  double cost = 0.0;  // Σ (r/σ)²
  bool consistent = false;
};

struct Fix {
  Vec2 position = Vec2::Zero();
  std::optional<double> heading_rad;                     // bearings only
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // σ²(JᵀJ)⁻¹, position block
  std::optional<double> crlb_rmse_m;                     // when the request gives sigma_rad
  double residual_rad = 0.0;                             // RMS of the measurement residuals
  double cost = 0.0;                                     // Σ (r/σ)²
  int iterations = 0;
  bool converged = true;
  Method method = Method::closed_form;
  int redundancy = 0;  // measurements minus unknowns

  // Anonymous signals only.
  Assignment assignment;
  std::optional<Alternative> runner_up;
  std::optional<double> ambiguity_margin;  // runner_up.cost - cost
  std::size_t assignments_tried = 0;
  std::size_t assignments_consistent = 0;
};

Result<Fix> locate(const LocateRequest& request);

}  // namespace swarm::positioning
