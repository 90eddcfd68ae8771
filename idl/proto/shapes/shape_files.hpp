#pragma once
// The shapes' own functions, one file each (the registry, shapes.cpp, lists them).

#include "swarm/scenario/shapes.hpp"

namespace swarm::scenario {

std::optional<ShapeProblem> check_circle(const Formation& spec);
ShapeLayout circle_layout(const Formation& spec);
std::optional<ShapeProblem> check_cone(const Formation& spec);
ShapeLayout cone_layout(const Formation& spec);
std::optional<ShapeProblem> check_hexagon(const Formation& spec);
ShapeLayout hexagon_layout(const Formation& spec);
std::optional<ShapeProblem> check_slot_list(const Formation& spec);
ShapeLayout slot_list_layout(const Formation& spec);

// The checks every shape shares: a length of the formation (positive, at most kMaxLengthM), a
// coordinate (finite, within ±kMaxLengthM).
bool shape_length(double v);
bool shape_coordinate(double v);
extern const std::string kShapeLength;  // "must be a positive number of metres, at most 100000"

}  // namespace swarm::scenario
