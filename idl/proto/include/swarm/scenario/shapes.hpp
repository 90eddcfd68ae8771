#pragma once
// Formation shapes as a registry: each shape is one file under idl/proto/shapes/ and one entry of
// shapes.cpp, named after the field of scenario.proto's `Formation.shape` oneof that selects it (its
// parameters are that field's message). A shape checks its parameters and lays out its slots; the
// loader and control::formation_from_spec ask the registry, never a shape by name.

#include "swarm/scenario/scenario.pb.h"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace swarm::scenario {

struct ShapeSlot {
  int id = 0;
  double x_m = 0.0;
  double y_m = 0.0;
};

// Where a shape puts its drones, in the formation frame.
struct ShapeLayout {
  std::vector<ShapeSlot> slots;
  int origin = -1;          // the drone at the frame's origin (always emits); -1: the slot nearest (0, 0)
  int axis = -1;            // the drone on +x; -1: the slot nearest the origin drone
  double spacing_m = 0.0;   // nearest-neighbour distance; 0: measured on the slots
  double radius_m = 0.0;    // a ring of drones evenly around the origin drone (scored for its spread); 0: none
  std::string description;  // for logs and reports, e.g. "hexagon cell, side 50 m"
};

// A parameter that does not make the shape: the path below `formation.<shape>` (field, index; -1 for
// a singular field) and why.
struct ShapeProblem {
  std::vector<std::pair<std::string, int>> path;
  std::string message;
};

struct ShapeRegistration {
  std::string_view name;  // the `Formation.shape` field, e.g. "circle"
  std::string_view summary;
  std::optional<ShapeProblem> (*check)(const Formation& spec);  // the scenario's limits (scenario_file.hpp)
  ShapeLayout (*layout)(const Formation& spec);                 // a checked spec
};

std::span<const ShapeRegistration> formation_shapes();
// The shape `spec` selects; nullptr when none is set (or no registered shape has that field).
const ShapeRegistration* shape_of(const Formation& spec);
// Its layout; std::invalid_argument when `spec` selects no registered shape.
ShapeLayout shape_layout(const Formation& spec);

}  // namespace swarm::scenario
