#pragma once
// Validation of a LocateRequest and its translation into the solver's indexed Problem.

#include "swarm/positioning/locate.hpp"
#include "swarm/positioning/problem.hpp"

#include <string>
#include <vector>

namespace swarm::positioning::detail {

struct CompiledRequest {
  Problem problem;                  // emitters: the known ones (FY00 first), then one slot per signal
  std::vector<EmitterId> known_ids; // by index
  std::vector<std::string> signals; // anonymous signal k sits at index known_ids.size() + k
  std::vector<Emitter> candidates;  // slots for the signals, known ids removed
  double sigma_rad = 0.0;           // the request's, or the default
};

Result<CompiledRequest> compile_request(const LocateRequest& request);

// Scale of the emitter layout, for relative tolerances.
double layout_scale(const std::vector<Vec2>& points);

}  // namespace swarm::positioning::detail
