// The formation shape registry: every shape the schema can select is registered, and every
// registered shape lays out a formation the controller can fly.
#include "swarm/control/formation.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/scenario/shapes.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace swarm::control {
namespace {

TEST(ShapeRegistry, EveryShapeTheSchemaCanSelectIsRegisteredOnce) {
  const google::protobuf::OneofDescriptor* oneof = scenario::Formation::descriptor()->FindOneofByName("shape");
  ASSERT_NE(oneof, nullptr);
  std::set<std::string> schema, registered;
  for (int i = 0; i < oneof->field_count(); ++i) schema.insert(oneof->field(i)->name());
  for (const scenario::ShapeRegistration& s : scenario::formation_shapes()) {
    EXPECT_TRUE(registered.insert(std::string(s.name)).second) << s.name << " registered twice";
    EXPECT_FALSE(s.summary.empty()) << s.name;
  }
  EXPECT_EQ(schema, registered) << "a Formation.shape field without a registered shape, or a shape the schema cannot select";
  EXPECT_EQ(scenario::shape_of(scenario::Formation{}), nullptr) << "no shape set";
  EXPECT_THROW(scenario::shape_layout(scenario::Formation{}), std::invalid_argument);
}

TEST(ShapeRegistry, EachShapeLaysOutWhatItsParametersSay) {
  // One spec per shape, each checked, laid out, and flown as a Formation.
  std::vector<scenario::Formation> specs(4);
  specs[0].mutable_circle()->set_radius_m(100);
  specs[0].mutable_circle()->set_count(9);
  specs[1].mutable_cone()->set_rows(5);
  specs[1].mutable_cone()->set_spacing_m(50);
  specs[2].mutable_hexagon()->set_spacing_m(50);
  for (const auto& [id, x, y] : {std::tuple{4, 1.0, 2.0}, {7, 30.0, 0.0}, {9, 0.0, 40.0}}) {
    auto* slot = specs[3].mutable_slots()->add_slot();
    slot->set_id(id);
    slot->set_x_m(x);
    slot->set_y_m(y);
  }
  const std::vector<std::size_t> sizes{10, 15, 7, 3};
  const std::vector<std::pair<int, int>> frame{{0, 1}, {13, 1}, {0, 1}, {4, 7}};
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const scenario::ShapeRegistration* shape = scenario::shape_of(specs[k]);
    ASSERT_NE(shape, nullptr) << k;
    EXPECT_FALSE(shape->check(specs[k]).has_value()) << shape->name;
    const Formation f = formation_from_spec(specs[k]);
    EXPECT_EQ(f.size(), sizes[k]) << shape->name;
    EXPECT_EQ(f.origin_id(), frame[k].first) << shape->name;
    EXPECT_EQ(f.axis_id(), frame[k].second) << shape->name;
    // The laid-out shapes put their origin drone at (0, 0); a slot list's is the slot nearest it.
    if (shape->name != "slots") {
      EXPECT_NEAR(f.slot(f.origin_id())->norm(), 0.0, 1e-9) << shape->name;
    }
    EXPECT_GT(f.spacing_m(), 0.0) << shape->name;
    EXPECT_FALSE(f.describe().empty()) << shape->name;
  }
  // A parameter out of its range is refused with its field below formation.<shape>.
  scenario::Formation bad;
  bad.mutable_cone()->set_rows(41);
  const auto problem = scenario::shape_of(bad)->check(bad);
  ASSERT_TRUE(problem.has_value());
  ASSERT_EQ(problem->path.size(), 1u);
  EXPECT_EQ(problem->path[0].first, "rows");
}

}  // namespace
}  // namespace swarm::control
