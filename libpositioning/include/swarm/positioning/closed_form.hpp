#pragma once
// Closed-form fixes from three emitters. Unsigned pair angles leave the side of each chord open, so
// they give up to four candidate positions; bearings fix the orientation and give one. Candidates are
// raw: locate() checks each against every measurement and resolves what is left with the prior.

#include "swarm/positioning/geometry.hpp"
#include "swarm/positioning/problem.hpp"

#include <array>

namespace swarm::positioning {

enum class ClosedFormKind {
  // Inversion (linear): a circle through the reference emitter r, |X - e_r|² = 2 c·(X - e_r), is the
  // line 2 c·q = 1 in q = (X - e_r)/|X - e_r|². Two circles, one 2x2 solve. FY00 at the origin makes
  // this the formation frame directly.
  inversion,
  // The seed's construction (§2.1.1-2.1.2, eqs. (1)-(5)): the two inscribed-angle circles through the
  // reference emitter meet a second time at the receiver, the mirror image of the reference emitter
  // in the line of centres.
  inscribed_circles,
};

// The emitter triple a closed form uses: a reference emitter and two others, each with a measured
// angle (or bearing difference) to the reference.
struct Triple {
  int reference = -1;
  int first = -1;
  int second = -1;
  double first_angle = 0.0;   // angle between reference and first, as measured (signed for bearings)
  double second_angle = 0.0;  // angle between reference and second
  bool signed_angles = false; // true for bearings: no side ambiguity
};

struct Candidates {
  std::array<Vec2, 4> position;
  int count = 0;
  // Sign choices whose two circles coincide: every point of that circle's arc fits the triple's two
  // angles. Kept so the caller can check whether the other measurements rule the arc out.
  std::array<Circle, 4> singular_circle;
  int singular_count = 0;
};

// Picks the triple: FY00 (index 0 after locate's ordering) as reference when it has two partners,
// otherwise the first emitter that has. count == 0 when no triple exists.
bool choose_triple(const Problem& problem, Triple& out);

Candidates closed_form_candidates(const Problem& problem, const Triple& triple, ClosedFormKind kind);

}  // namespace swarm::positioning
