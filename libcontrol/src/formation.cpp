#include "swarm/control/formation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace swarm::control {
namespace {

double nearest_neighbour(const std::vector<Slot>& slots) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < slots.size(); ++i)
    for (std::size_t j = i + 1; j < slots.size(); ++j)
      best = std::min(best, (slots[i].position - slots[j].position).norm());
  return best;
}

}  // namespace

Formation Formation::from_layout(const scenario::ShapeLayout& layout) {
  Formation f;
  f.description_ = layout.description;
  for (const scenario::ShapeSlot& s : layout.slots) f.slots_.push_back({s.id, Vec2(s.x_m, s.y_m)});
  auto nearest_to = [&](const Vec2& p, int skip) {
    int best = -1;
    double d = std::numeric_limits<double>::infinity();
    for (const Slot& s : f.slots_)
      if (s.id != skip && (s.position - p).norm() < d) {
        d = (s.position - p).norm();
        best = s.id;
      }
    return best;
  };
  f.origin_ = layout.origin >= 0 ? layout.origin : nearest_to(Vec2::Zero(), -1);
  f.axis_ = layout.axis >= 0 ? layout.axis : nearest_to(*f.slot(f.origin_), f.origin_);
  f.spacing_ = layout.spacing_m > 0.0 ? layout.spacing_m : nearest_neighbour(f.slots_);
  f.radius_ = layout.radius_m;
  return f;
}

Formation Formation::circle(double radius_m, int count) {
  scenario::Formation spec;
  spec.mutable_circle()->set_radius_m(radius_m);
  spec.mutable_circle()->set_count(count);
  return from_layout(scenario::shape_layout(spec));
}

Formation Formation::cone(int rows, double spacing_m) {
  scenario::Formation spec;
  spec.mutable_cone()->set_rows(rows);
  spec.mutable_cone()->set_spacing_m(spacing_m);
  return from_layout(scenario::shape_layout(spec));
}

Formation Formation::hexagon(double spacing_m) {
  scenario::Formation spec;
  spec.mutable_hexagon()->set_spacing_m(spacing_m);
  return from_layout(scenario::shape_layout(spec));
}

Formation Formation::from_slots(std::vector<Slot> slots) {
  scenario::ShapeLayout layout;
  for (const Slot& s : slots) layout.slots.push_back({s.id, s.position.x(), s.position.y()});
  layout.description = fmt::format("{} slots", slots.size());
  return from_layout(layout);
}

std::vector<int> Formation::ids() const {
  std::vector<int> out;
  for (const Slot& s : slots_) out.push_back(s.id);
  return out;
}

std::optional<Vec2> Formation::slot(int id) const {
  for (const Slot& s : slots_)
    if (s.id == id) return s.position;
  return std::nullopt;
}


}  // namespace swarm::control
