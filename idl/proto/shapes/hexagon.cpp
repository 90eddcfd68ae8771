// Seed §2.1: FY00 in the centre and FY01..FY06 on a regular hexagon of side `spacing_m`, FY01 on +x.
#include "shapes/shape_files.hpp"

#include <fmt/format.h>

namespace swarm::scenario {

std::optional<ShapeProblem> check_hexagon(const Formation& spec) {
  if (!shape_length(spec.hexagon().spacing_m())) return ShapeProblem{{{"spacing_m", -1}}, "spacing_m " + kShapeLength};
  return std::nullopt;
}

ShapeLayout hexagon_layout(const Formation& spec) {
  // A regular hexagon of side s is the circle of radius s through six drones.
  Formation circle;
  circle.mutable_circle()->set_radius_m(spec.hexagon().spacing_m());
  circle.mutable_circle()->set_count(6);
  ShapeLayout l = circle_layout(circle);
  l.description = fmt::format("hexagon cell, side {} m", spec.hexagon().spacing_m());
  return l;
}

}  // namespace swarm::scenario
