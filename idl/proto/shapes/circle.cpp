// FY00 at the centre, `count` drones evenly on the circle counter-clockwise, FY01 on +x.
#include "shapes/shape_files.hpp"
#include "swarm/scenario/scenario_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace swarm::scenario {

std::optional<ShapeProblem> check_circle(const Formation& spec) {
  const Circle& c = spec.circle();
  if (!shape_length(c.radius_m())) return ShapeProblem{{{"radius_m", -1}}, "radius_m " + kShapeLength};
  if (c.count() < 3 || c.count() > kMaxDrones - 1)
    return ShapeProblem{{{"count", -1}},
                        fmt::format("count must be in [3, {}]: a formation has at most {} drones (the centre and the circle)", kMaxDrones - 1, kMaxDrones)};
  return std::nullopt;
}

ShapeLayout circle_layout(const Formation& spec) {
  const double radius_m = spec.circle().radius_m();
  const int count = spec.circle().count();
  ShapeLayout l;
  l.slots.push_back({0, 0.0, 0.0});
  for (int k = 1; k <= count; ++k) {
    const double a = 2.0 * std::numbers::pi * (k - 1) / count;
    l.slots.push_back({k, radius_m * std::cos(a), radius_m * std::sin(a)});
  }
  l.origin = 0;
  l.axis = 1;
  l.radius_m = radius_m;
  l.description = fmt::format("circle of {} around FY00, radius {} m", count, radius_m);
  return l;
}

}  // namespace swarm::scenario
