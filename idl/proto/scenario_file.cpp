#include "swarm/scenario/scenario_file.hpp"

#include "swarm/scenario/shapes.hpp"
#include "shapes/shape_files.hpp"

#include <fmt/format.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace swarm::scenario {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::TextFormat;

class Collector : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, int column, const std::string& message) override {
    if (!first) first = LoadError{"", line + 1, column + 1, "", message};
  }
  void AddWarning(int, int, const std::string&) override {}
  std::optional<LoadError> first;
};

// Finds where a field was written, by a dotted path of (name, index) steps from the root message.
class Locator {
 public:
  Locator(const TextFormat::ParseInfoTree& tree, const std::string& file) : root_(tree), file_(file) {}

  struct Step {
    const char* field;
    int index = -1;  // -1 for a singular field
  };

  LoadError error(const Message& root, std::initializer_list<Step> path, const std::string& message) const {
    return error(root, std::vector<Step>(path), message);
  }
  LoadError error(const Message& root, const std::vector<Step>& path, const std::string& message) const {
    const TextFormat::ParseInfoTree* tree = &root_;
    const Message* msg = &root;
    std::string dotted;
    int line = 0, column = 0;
    for (const Step& step : path) {
      const FieldDescriptor* fd = msg->GetDescriptor()->FindFieldByName(step.field);
      if (!fd || !tree) break;
      dotted += (dotted.empty() ? "" : ".") + std::string(step.field) + (step.index >= 0 ? fmt::format("[{}]", step.index) : "");
      const auto loc = tree->GetLocation(fd, step.index);
      if (loc.line >= 0) {
        line = loc.line + 1;
        column = loc.column + 1;
      }
      if (fd->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) break;
      const auto* reflection = msg->GetReflection();
      const bool present = fd->is_repeated() ? step.index < reflection->FieldSize(*msg, fd) : reflection->HasField(*msg, fd);
      if (!present) break;
      tree = tree->GetTreeForNested(fd, step.index);
      msg = fd->is_repeated() ? &reflection->GetRepeatedMessage(*msg, fd, step.index) : &reflection->GetMessage(*msg, fd);
    }
    return LoadError{file_, line, column, dotted, message};
  }

 private:
  const TextFormat::ParseInfoTree& root_;
  std::string file_;
};

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

std::optional<LoadError> validate(const Scenario& s, const Locator& at) {
  const Mission& m = s.mission();
  const Simulation& sim = s.simulation();
  if (!m.has_formation() || m.formation().shape_case() == Formation::SHAPE_NOT_SET)
    return at.error(s, {{"mission"}, {"formation"}}, "a scenario needs a mission with a formation (circle, cone, hexagon or slots)");
  const Formation& f = m.formation();
  const ShapeRegistration* shape = shape_of(f);
  if (!shape) return at.error(s, {{"mission"}, {"formation"}}, "the formation's shape is not a registered one");
  if (const auto problem = shape->check(f)) {
    // Named from the scenario's root: mission.formation.<shape>.<the shape's path>.
    const std::string name(shape->name);
    std::vector<Locator::Step> path{{"mission"}, {"formation"}, {name.c_str()}};
    for (const auto& [field, index] : problem->path) path.push_back({field.c_str(), index});
    return at.error(s, path, problem->message);
  }
  const std::vector<int> ids = formation_ids(f);
  auto known = [&](int id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); };

  for (int i = 0; i < sim.initial().drone_size(); ++i) {
    const InitialPosition& d = sim.initial().drone(i);
    if (!known(d.id()))
      return at.error(s, {{"simulation"}, {"initial"}, {"drone", i}, {"id"}}, fmt::format("drone {} is not in the formation", d.id()));
    if (d.where_case() == InitialPosition::WHERE_NOT_SET)
      return at.error(s, {{"simulation"}, {"initial"}, {"drone", i}}, "give polar { rho_m theta_deg } or cartesian { x_m y_m }");
    const double a = d.has_polar() ? d.polar().rho_m() : d.cartesian().x_m();
    const double b = d.has_polar() ? d.polar().theta_deg() : d.cartesian().y_m();
    if (!shape_coordinate(a) || !std::isfinite(b) || (!d.has_polar() && !shape_coordinate(b)) || (d.has_polar() && d.polar().rho_m() < 0))
      return at.error(s, {{"simulation"}, {"initial"}, {"drone", i}, {d.has_polar() ? "polar" : "cartesian"}},
                      fmt::format("coordinates must be finite, lengths within ±{:g} m (and rho_m >= 0)", kMaxLengthM));
  }
  const double dev = sim.initial().random_deviation_fraction();
  if (!(dev >= 0.0 && dev <= 0.5))
    return at.error(s, {{"simulation"}, {"initial"}, {"random_deviation_fraction"}}, "random_deviation_fraction must be in [0, 0.5]");
  if (!(m.noise().bearing_sigma_deg() >= 0.0 && m.noise().bearing_sigma_deg() < 10.0))
    return at.error(s, {{"mission"}, {"noise"}, {"bearing_sigma_deg"}}, "bearing_sigma_deg must be in [0, 10)");
  if (!(sim.disturbance().outlier_fraction() >= 0.0 && sim.disturbance().outlier_fraction() <= 0.5))
    return at.error(s, {{"simulation"}, {"disturbance"}, {"outlier_fraction"}}, "outlier_fraction must be in [0, 0.5]: a majority of gross errors is no longer an outlier");
  if (!(sim.disturbance().outlier_deg() >= 0.0 && sim.disturbance().outlier_deg() <= 90.0))
    return at.error(s, {{"simulation"}, {"disturbance"}, {"outlier_deg"}}, "outlier_deg must be in [0, 90]");
  if (!(m.noise().drift_m() >= 0.0 && m.noise().drift_m() < kMaxLengthM))
    return at.error(s, {{"mission"}, {"noise"}, {"drift_m"}}, "drift_m must be a length >= 0 (0: no drift)");
  if (m.noise().drift_m() > 0.0 && m.has_flight_plan())
    return at.error(s, {{"mission"}, {"noise"}, {"drift_m"}}, "drift_m is for hovering formations: a flight models its own dead reckoning (controller.dead_reckoning_noise_m)");
  const Attitude& j = sim.disturbance().attitude_jitter_deg();
  for (const auto& [value, name] : {std::pair{j.roll(), "roll"}, {j.pitch(), "pitch"}, {j.yaw(), "yaw"}})
    if (!(value >= 0.0 && value < 45.0)) return at.error(s, {{"simulation"}, {"disturbance"}, {"attitude_jitter_deg"}, {name}}, "jitter must be in [0, 45) degrees");
  if (!(m.emitter_policy().quiet_below_m() >= 0.0 && m.emitter_policy().quiet_below_m() < kMaxLengthM))
    return at.error(s, {{"mission"}, {"emitter_policy"}, {"quiet_below_m"}}, "quiet_below_m must be a length >= 0 (0: emission control off)");
  const int k = m.emitter_policy().max_emitters();
  if (k < 2 || k >= static_cast<int>(ids.size()) - 1)
    return at.error(s, {{"mission"}, {"emitter_policy"}, {"max_emitters"}},
                    fmt::format("max_emitters must be in [2, {}]: a fix needs three emitters and somebody must listen", ids.size() - 2));
  for (int i = 0; i < m.trusted_reference_size(); ++i)
    if (!known(m.trusted_reference(i)))
      return at.error(s, {{"mission"}, {"trusted_reference", i}}, fmt::format("trusted reference {} is not in the formation", m.trusted_reference(i)));
  if (m.trusted_reference_size() == 1)
    return at.error(s, {{"mission"}, {"trusted_reference", 0}}, "give two trusted references (origin and axis) or none for the default");
  if (!(m.controller().gain() > 0.0 && m.controller().gain() <= 1.0))
    return at.error(s, {{"mission"}, {"controller"}, {"gain"}}, "gain must be in (0, 1]");
  if (!finite_positive(m.stop().tolerance_m())) return at.error(s, {{"mission"}, {"stop"}, {"tolerance_m"}}, "tolerance_m must be positive");
  if (m.stop().max_rounds() < 1 || m.stop().max_rounds() > 100000)
    return at.error(s, {{"mission"}, {"stop"}, {"max_rounds"}}, "max_rounds must be in [1, 100000]");
  if (m.stop().keep_station_rounds() < 0 || m.stop().keep_station_rounds() > 100000)
    return at.error(s, {{"mission"}, {"stop"}, {"keep_station_rounds"}}, "keep_station_rounds must be in [0, 100000]");
  if (m.stop().keep_station_rounds() > 0 && !(m.emitter_policy().quiet_below_m() > 0.0))
    return at.error(s, {{"mission"}, {"stop"}, {"keep_station_rounds"}},
                    "keep_station_rounds needs emitter_policy.quiet_below_m > 0: the predicted error that calls a round");
  if (m.stop().keep_station_rounds() > 0 && m.has_flight_plan())
    return at.error(s, {{"mission"}, {"stop"}, {"keep_station_rounds"}}, "keep_station_rounds is for hovering formations, not flights");
  if (m.snapshots_per_round() < 1 || m.snapshots_per_round() > 1000)
    return at.error(s, {{"mission"}, {"snapshots_per_round"}}, "snapshots_per_round must be in [1, 1000]");
  const Kinematics& kin = m.kinematics();
  for (const auto& [value, name] : {std::pair{kin.max_speed_mps(), "max_speed_mps"}, {kin.max_accel_mps2(), "max_accel_mps2"},
                                    {kin.round_duration_s(), "round_duration_s"}, {kin.max_turn_rate_deg_s(), "max_turn_rate_deg_s"}})
    if (!finite_positive(value) || value > 1e4) return at.error(s, {{"mission"}, {"kinematics"}, {name}}, "must be positive, at most 1e4");
  for (const auto& [value, name] : {std::pair{m.controller().dead_reckoning_noise_m(), "dead_reckoning_noise_m"}, {m.controller().fix_noise_floor_m(), "fix_noise_floor_m"},
                                    {m.controller().correct_below_m(), "correct_below_m"}, {m.controller().slot_prior_m(), "slot_prior_m"},
                                    {m.controller().imu_heading_noise_deg(), "imu_heading_noise_deg"}})
    if (!(value >= 0.0 && std::isfinite(value))) return at.error(s, {{"mission"}, {"controller"}, {name}}, "must be a finite number >= 0");
  if (!(m.controller().heading_smoothing() > 0.0 && m.controller().heading_smoothing() <= 1.0))
    return at.error(s, {{"mission"}, {"controller"}, {"heading_smoothing"}}, "must be in (0, 1]: the weight of each heading reading");
  if (m.has_flight_plan()) {
    const FlightPlan& plan = m.flight_plan();
    if (plan.leg_size() == 0) return at.error(s, {{"mission"}, {"flight_plan"}}, "a flight plan needs at least one leg");
    if (!finite_positive(plan.time_step_s()) || !finite_positive(plan.round_period_s()) || plan.round_period_s() < plan.time_step_s())
      return at.error(s, {{"mission"}, {"flight_plan"}, {"round_period_s"}}, "time_step_s and round_period_s must be positive, period >= step");
    for (const auto& [value, name] : {std::pair{plan.leader_accel_mps2(), "leader_accel_mps2"}, {plan.leader_turn_accel_deg_s2(), "leader_turn_accel_deg_s2"}})
      if (!(value >= 0.0 && std::isfinite(value))) return at.error(s, {{"mission"}, {"flight_plan"}, {name}}, "must be a finite number >= 0 (0: the airframe's limit)");
    double total_s = 0.0;
    for (const Leg& leg : plan.leg()) total_s += leg.duration_s();
    if (!(total_s / plan.time_step_s() <= 1e7))
      return at.error(s, {{"mission"}, {"flight_plan"}, {"time_step_s"}}, "the plan has more than 10 million steps of time_step_s");
    for (int i = 0; i < plan.leg_size(); ++i) {
      const Leg& leg = plan.leg(i);
      if (!finite_positive(leg.duration_s())) return at.error(s, {{"mission"}, {"flight_plan"}, {"leg", i}, {"duration_s"}}, "duration_s must be positive");
      if (!(leg.speed_mps() >= 0.0 && leg.speed_mps() <= kin.max_speed_mps()))
        return at.error(s, {{"mission"}, {"flight_plan"}, {"leg", i}, {"speed_mps"}}, "speed_mps must be in [0, kinematics.max_speed_mps]");
      if (!(std::abs(leg.turn_rate_deg_s()) <= kin.max_turn_rate_deg_s()))
        return at.error(s, {{"mission"}, {"flight_plan"}, {"leg", i}, {"turn_rate_deg_s"}}, "turn_rate_deg_s exceeds kinematics.max_turn_rate_deg_s");
    }
  }
  return std::nullopt;
}

}  // namespace

std::string LoadError::what() const {
  std::string where = file;
  if (line > 0) where += fmt::format(":{}:{}", line, column);
  return fmt::format("{}: {}{}", where, field.empty() ? "" : field + ": ", message);
}

std::vector<int> formation_ids(const Formation& f) {
  std::vector<int> ids;
  if (const ShapeRegistration* shape = shape_of(f))
    for (const ShapeSlot& slot : shape->layout(f).slots) ids.push_back(slot.id);
  return ids;
}

std::optional<LoadError> parse_scenario(const std::string& text, const std::string& name, Scenario& out) {
  if (text.size() > kMaxFileBytes)
    return LoadError{name, 0, 0, "", fmt::format("{} bytes: larger than the limit of {} for a scenario", text.size(), kMaxFileBytes)};
  TextFormat::Parser parser;
  Collector collector;
  TextFormat::ParseInfoTree tree;
  parser.RecordErrorsTo(&collector);
  parser.WriteLocationsTo(&tree);
  out.Clear();
  if (!parser.ParseFromString(text, &out)) {
    LoadError e = collector.first.value_or(LoadError{"", 0, 0, "", "not a valid scenario"});
    e.file = name;
    return e;
  }
  return validate(out, Locator(tree, name));
}

std::optional<LoadError> load_scenario(const std::string& path, Scenario& out) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return LoadError{path, 0, 0, "", "is a directory, not a scenario file"};
  std::ifstream in(path);
  if (!in) return LoadError{path, 0, 0, "", "cannot open the file"};
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxFileBytes)
    return LoadError{path, 0, 0, "", fmt::format("{} bytes: larger than the limit of {} for a scenario file", size, kMaxFileBytes)};
  // Read at most one byte past the limit: a pipe (`<(...)`) is a fine scenario, /dev/zero is not, and
  // neither has a size to check first.
  std::string text;
  char chunk[65536];
  while (text.size() <= kMaxFileBytes && in.read(chunk, sizeof chunk).gcount() > 0) text.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxFileBytes)
    return LoadError{path, 0, 0, "", fmt::format("more than {} bytes: larger than the limit for a scenario file", kMaxFileBytes)};
  return parse_scenario(text, path, out);
}

std::optional<LoadError> load_mission(const std::string& path, Mission& out) {
  Scenario s;
  if (auto e = load_scenario(path, s)) return e;
  out = s.mission();  // the simulation part goes with `s`
  return std::nullopt;
}

}  // namespace swarm::scenario
