// Any slot list: the origin drone is the slot nearest (0, 0), the axis drone the nearest other one.
#include "shapes/shape_files.hpp"
#include "swarm/scenario/scenario_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

namespace swarm::scenario {

const std::string kShapeLength = fmt::format("must be a positive number of metres, at most {:g}", kMaxLengthM);

bool shape_length(double v) { return std::isfinite(v) && v > 0.0 && v <= kMaxLengthM; }
bool shape_coordinate(double v) { return std::isfinite(v) && std::abs(v) <= kMaxLengthM; }

std::optional<ShapeProblem> check_slot_list(const Formation& spec) {
  const SlotList& list = spec.slots();
  if (list.slot_size() < 3 || list.slot_size() > kMaxDrones)
    return ShapeProblem{{}, fmt::format("a slot list needs 3 to {} slots, not {}", kMaxDrones, list.slot_size())};
  std::set<int> ids;
  for (int i = 0; i < list.slot_size(); ++i) {
    const Slot& slot = list.slot(i);
    if (!slot.has_id() || slot.id() < 0 || slot.id() > kMaxDroneId)
      return ShapeProblem{{{"slot", i}, {"id", -1}}, fmt::format("every slot needs an id in [0, {}]", kMaxDroneId)};
    if (!ids.insert(slot.id()).second) return ShapeProblem{{{"slot", i}, {"id", -1}}, fmt::format("slot id {} is used twice", slot.id())};
    if (!shape_coordinate(slot.x_m()) || !shape_coordinate(slot.y_m()))
      return ShapeProblem{{{"slot", i}}, fmt::format("slot coordinates must be finite, within ±{:g} m", kMaxLengthM)};
  }
  return std::nullopt;
}

ShapeLayout slot_list_layout(const Formation& spec) {
  ShapeLayout l;
  for (const Slot& s : spec.slots().slot()) l.slots.push_back({s.id(), s.x_m(), s.y_m()});
  l.description = fmt::format("{} slots", l.slots.size());
  return l;  // origin, axis and spacing from the slots (control::formation_from_spec)
}

}  // namespace swarm::scenario
