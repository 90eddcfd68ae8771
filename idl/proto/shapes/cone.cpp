// An equilateral triangular lattice: FY01 at the apex on +x, rows of 1, 2, 3, ... drones, the origin at
// the base drone nearest the middle of the base row (docs/problem.md's coordinates: FY13 for five rows).
#include "shapes/shape_files.hpp"

#include <fmt/format.h>

#include <cmath>

namespace swarm::scenario {

std::optional<ShapeProblem> check_cone(const Formation& spec) {
  if (spec.cone().rows() < 2 || spec.cone().rows() > 40) return ShapeProblem{{{"rows", -1}}, "rows must be in [2, 40]"};
  if (!shape_length(spec.cone().spacing_m())) return ShapeProblem{{{"spacing_m", -1}}, "spacing_m " + kShapeLength};
  return std::nullopt;
}

ShapeLayout cone_layout(const Formation& spec) {
  const int rows = spec.cone().rows();
  const double spacing_m = spec.cone().spacing_m();
  const double row_step = spacing_m * std::sqrt(3.0) / 2.0;
  ShapeLayout l;
  int id = 1;
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j <= r; ++j) l.slots.push_back({id++, (rows - 1 - r) * row_step, spacing_m * (0.5 * r - j)});
  const int base_first = rows * (rows - 1) / 2 + 1;
  l.origin = base_first + (rows - 1) / 2;
  l.axis = 1;
  // Shift so the origin drone sits at (0, 0) (it already does for an odd number of rows).
  const ShapeSlot shift = l.slots[static_cast<std::size_t>(l.origin - 1)];
  for (ShapeSlot& s : l.slots) {
    s.x_m -= shift.x_m;
    s.y_m -= shift.y_m;
  }
  l.spacing_m = spacing_m;
  l.description = fmt::format("cone of {} drones, spacing {} m", l.slots.size(), spacing_m);
  return l;
}

}  // namespace swarm::scenario
