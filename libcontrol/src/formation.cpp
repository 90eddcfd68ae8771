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

Formation Formation::circle(double radius_m, int count) {
  Formation f;
  f.kind_ = Kind::circle;
  f.slots_.push_back({0, Vec2::Zero()});
  for (int k = 1; k <= count; ++k) {
    const double a = 2.0 * std::numbers::pi * (k - 1) / count;
    f.slots_.push_back({k, Vec2(radius_m * std::cos(a), radius_m * std::sin(a))});
  }
  f.origin_ = 0;
  f.axis_ = 1;
  f.radius_ = radius_m;
  f.spacing_ = nearest_neighbour(f.slots_);
  return f;
}

Formation Formation::cone(int rows, double spacing_m) {
  Formation f;
  f.kind_ = Kind::cone;
  const double row_step = spacing_m * std::sqrt(3.0) / 2.0;
  int id = 1;
  for (int r = 0; r < rows; ++r)
    for (int j = 0; j <= r; ++j)
      f.slots_.push_back({id++, Vec2((rows - 1 - r) * row_step, spacing_m * (0.5 * r - j))});
  // Origin: the base drone nearest the middle of the base row (FY13 for five rows).
  const int base_first = rows * (rows - 1) / 2 + 1;
  f.origin_ = base_first + (rows - 1) / 2;
  f.axis_ = 1;
  // Shift so the origin drone sits at (0, 0) (it already does for an odd number of rows).
  const Vec2 shift = f.slots_[f.origin_ - 1].position;
  for (Slot& s : f.slots_) s.position -= shift;
  f.spacing_ = spacing_m;
  return f;
}

Formation Formation::hexagon(double spacing_m) {
  Formation f = circle(spacing_m, 6);
  f.kind_ = Kind::hexagon;
  return f;
}

Formation Formation::from_slots(std::vector<Slot> slots) {
  Formation f;
  f.kind_ = Kind::slots;
  f.slots_ = std::move(slots);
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
  f.origin_ = nearest_to(Vec2::Zero(), -1);
  f.axis_ = nearest_to(*f.slot(f.origin_), f.origin_);
  f.spacing_ = nearest_neighbour(f.slots_);
  return f;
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

std::string Formation::describe() const {
  switch (kind_) {
    case Kind::circle: return fmt::format("circle of {} around FY00, radius {} m", slots_.size() - 1, radius_);
    case Kind::cone: return fmt::format("cone of {} drones, spacing {} m", slots_.size(), spacing_);
    case Kind::hexagon: return fmt::format("hexagon cell, side {} m", radius_);
    case Kind::slots: return fmt::format("{} slots", slots_.size());
  }
  return "formation";
}

}  // namespace swarm::control
