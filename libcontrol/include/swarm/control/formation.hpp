#pragma once
// Formations: the slots drones should occupy, in the formation frame (origin at the origin drone,
// +x towards the axis drone), laid out by a registered shape (swarm/scenario/shapes.hpp: circle,
// cone, hexagon cell, any slot list).

#include "swarm/positioning/measurement.hpp"
#include "swarm/scenario/shapes.hpp"

#include <optional>
#include <string>
#include <vector>

namespace swarm::control {

using positioning::Vec2;

struct Slot {
  int id = 0;
  Vec2 position = Vec2::Zero();
};

class Formation {
 public:
  // A shape's layout: its slots, origin and axis drones (or the nearest ones), spacing and radius.
  static Formation from_layout(const scenario::ShapeLayout& layout);
  // The registered shapes' layouts by their parameters (what a scenario's formation block says).
  // FY00 at the centre, `count` drones on the circle, FY01 on +x, numbered counter-clockwise.
  static Formation circle(double radius_m, int count);
  // Triangular lattice of `rows` rows, FY01 at the apex on +x, origin at the middle of the base row
  // (docs/problem.md's coordinates: FY13 at the origin for five rows).
  static Formation cone(int rows, double spacing_m);
  // Seed §2.1: FY00 in the centre and FY01..FY06 on a regular hexagon of side `spacing_m`.
  static Formation hexagon(double spacing_m);
  // Any slot list; the origin drone is the slot nearest (0, 0), the axis drone the nearest other one.
  static Formation from_slots(std::vector<Slot> slots);

  [[nodiscard]] const std::vector<Slot>& slots() const { return slots_; }
  [[nodiscard]] std::vector<int> ids() const;
  [[nodiscard]] std::optional<Vec2> slot(int id) const;
  [[nodiscard]] int origin_id() const { return origin_; }  // always emits (FY00's role)
  [[nodiscard]] int axis_id() const { return axis_; }      // +x of the frame (FY01's role)
  [[nodiscard]] double spacing_m() const { return spacing_; }  // nearest-neighbour distance
  [[nodiscard]] double radius_m() const { return radius_; }    // a ring around the origin (circle, hexagon); 0: none
  [[nodiscard]] std::size_t size() const { return slots_.size(); }
  [[nodiscard]] const std::string& describe() const { return description_; }

 private:
  std::string description_;
  std::vector<Slot> slots_;
  int origin_ = 0;
  int axis_ = 1;
  double spacing_ = 0.0;
  double radius_ = 0.0;
};

}  // namespace swarm::control
