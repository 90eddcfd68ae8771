// The formation shape registry: a new shape is a message in scenario.proto's `Formation.shape`
// oneof, a file under shapes/ and one entry here.
#include "swarm/scenario/shapes.hpp"

#include "shapes/shape_files.hpp"

#include <array>
#include <stdexcept>

namespace swarm::scenario {
namespace {

constexpr std::array kShapes{
    ShapeRegistration{"circle", "FY00 at the centre, `count` drones evenly on a circle, FY01 on +x", &check_circle, &circle_layout},
    ShapeRegistration{"cone", "a triangular lattice, FY01 at the apex, rows of 1, 2, 3, ... drones", &check_cone, &cone_layout},
    ShapeRegistration{"hexagon", "seed §2.1: FY00 in the centre, FY01..FY06 on a regular hexagon", &check_hexagon, &hexagon_layout},
    ShapeRegistration{"slots", "any list of slots (id, x, y)", &check_slot_list, &slot_list_layout},
};

}  // namespace

std::span<const ShapeRegistration> formation_shapes() { return kShapes; }

const ShapeRegistration* shape_of(const Formation& spec) {
  const google::protobuf::OneofDescriptor* shape = Formation::descriptor()->FindOneofByName("shape");
  const google::protobuf::FieldDescriptor* set = spec.GetReflection()->GetOneofFieldDescriptor(spec, shape);
  if (!set) return nullptr;
  for (const ShapeRegistration& s : kShapes)
    if (s.name == set->name()) return &s;
  return nullptr;
}

ShapeLayout shape_layout(const Formation& spec) {
  const ShapeRegistration* shape = shape_of(spec);
  if (!shape) throw std::invalid_argument("the formation selects no registered shape");
  return shape->layout(spec);
}

}  // namespace swarm::scenario
