// Noise-free fixes on the contest geometry: every receiver at its Table 1 position, every emitter
// triple drawn from the other drones at their Table 1 positions, both measurement models and both
// closed forms. A triple either recovers the receiver to 1e-9 m or is reported degenerate.
#include "contest_geometry.hpp"
#include "swarm/positioning/closed_form.hpp"
#include "swarm/positioning/geometry.hpp"
#include "swarm/positioning/locate.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <tuple>

namespace swarm::positioning {
namespace {

using testing::deg;
using testing::nominal_slot;
using testing::table1_position;

LocateRequest request_for(MeasurementModel model, int receiver, const std::vector<int>& emitters, double heading = 0.3) {
  LocateRequest r;
  const Vec2 p = table1_position(receiver);
  for (int id : emitters) r.emitters.push_back({id, table1_position(id)});
  if (model == MeasurementModel::pair_angles) {
    for (std::size_t i = 0; i < emitters.size(); ++i)
      for (std::size_t j = i + 1; j < emitters.size(); ++j)
        r.angles.push_back({emitters[i], emitters[j], subtended_angle(p, table1_position(emitters[i]), table1_position(emitters[j]))});
  } else {
    for (int id : emitters) r.bearings.push_back({id, wrap_angle(bearing_to(p, table1_position(id)) - heading)});
  }
  r.prior = Prior{nominal_slot(receiver), 20.0};
  return r;
}

struct Tally {
  int solved = 0;
  int degenerate = 0;
};

Tally sweep(MeasurementModel model, ClosedFormKind kind, bool refine) {
  Tally tally;
  for (int receiver = 1; receiver <= 9; ++receiver) {
    std::vector<int> others;
    for (int k = 0; k <= 9; ++k)
      if (k != receiver) others.push_back(k);
    for (std::size_t a = 0; a < others.size(); ++a)
      for (std::size_t b = a + 1; b < others.size(); ++b)
        for (std::size_t c = b + 1; c < others.size(); ++c) {
          LocateRequest r = request_for(model, receiver, {others[a], others[b], others[c]});
          r.options.closed_form = kind;
          r.options.refine = refine;
          const auto fix = locate(r);
          const std::string what = fmt::format("receiver FY{:02d}, emitters FY{:02d} FY{:02d} FY{:02d}", receiver,
                                               others[a], others[b], others[c]);
          if (!fix) {
            EXPECT_EQ(fix.error().code, ErrorCode::degenerate_geometry) << what << ": " << fix.error().message;
            ++tally.degenerate;
            continue;
          }
          EXPECT_LT((fix->position - table1_position(receiver)).norm(), 1e-9) << what;
          if (model == MeasurementModel::bearings) {
            EXPECT_NEAR(wrap_angle(*fix->heading_rad - 0.3), 0.0, 1e-9) << what;
          }
          ++tally.solved;
        }
  }
  return tally;
}

class EveryTriple : public ::testing::TestWithParam<std::tuple<MeasurementModel, ClosedFormKind, bool>> {};

TEST_P(EveryTriple, RecoversTable1PositionsTo1e9m) {
  const auto [model, kind, refine] = GetParam();
  const Tally t = sweep(model, kind, refine);
  // 9 receivers × C(9,3) triples. Table 1 positions are off the circle, so no triple should be
  // exactly degenerate; report how many were so the count is visible when it changes.
  EXPECT_EQ(t.solved + t.degenerate, 9 * 84);
  EXPECT_EQ(t.degenerate, 0);
}

std::string case_name(const ::testing::TestParamInfo<EveryTriple::ParamType>& param) {
  const auto [model, kind, refine] = param.param;
  return fmt::format("{}_{}_{}", model == MeasurementModel::bearings ? "bearings" : "angles",
                     kind == ClosedFormKind::inversion ? "inversion" : "seed_circles", refine ? "ml" : "closed_form");
}

INSTANTIATE_TEST_SUITE_P(ContestGeometry, EveryTriple,
                         ::testing::Combine(::testing::Values(MeasurementModel::pair_angles, MeasurementModel::bearings),
                                            ::testing::Values(ClosedFormKind::inversion, ClosedFormKind::inscribed_circles),
                                            ::testing::Bool()),
                         case_name);

TEST(InscribedAngleCircle, IsSeedEquationsOneAndTwoForFy00Fy01) {
  // Seed eq. (1)-(2): centre (R1 sin α, R1 cos α), R1 = R / (2 sin α) for chord FY00→FY01.
  const double big_r = 100.0;
  for (double alpha : {deg(20.0), deg(70.0), deg(110.0)}) {
    const Circle c = inscribed_angle_circle(Vec2::Zero(), Vec2(big_r, 0.0), alpha);
    const double r1 = big_r / (2.0 * std::sin(alpha));
    EXPECT_NEAR(c.center.x(), r1 * std::sin(alpha), 1e-12);
    EXPECT_NEAR(c.center.y(), r1 * std::cos(alpha), 1e-12);
    EXPECT_NEAR(c.radius, r1, 1e-12);
  }
}

TEST(InscribedAngleCircle, EveryPointOfTheArcSeesTheChordUnderTheAngle) {
  const Vec2 a(10.0, -5.0), b(80.0, 30.0);
  const double alpha = deg(35.0);
  const Circle c = inscribed_angle_circle(a, b, alpha);
  // Points on the arc on the side the oriented angle puts them.
  for (double t : {0.2, 0.9, 1.7}) {
    const Vec2 mid = 0.5 * (a + b);
    const Vec2 dir = (c.center - mid).normalized();
    const Vec2 p = c.center + c.radius * Vec2(std::cos(std::atan2(dir.y(), dir.x()) + t - 0.9),
                                              std::sin(std::atan2(dir.y(), dir.x()) + t - 0.9));
    EXPECT_NEAR(subtended_angle(p, a, b), alpha, 1e-12);
  }
}

TEST(ClosedForm, UnsignedAnglesGiveUpToFourCandidatesAndOneIsTheReceiver) {
  const Vec2 p = table1_position(2);
  const Problem problem = make_problem(MeasurementModel::pair_angles, {nominal_slot(0), nominal_slot(1), nominal_slot(4)}, p);
  Triple t;
  ASSERT_TRUE(choose_triple(problem, t));
  const Candidates c = closed_form_candidates(problem, t, ClosedFormKind::inversion);
  ASSERT_GE(c.count, 1);
  double best = 1e9;
  for (int i = 0; i < c.count; ++i) best = std::min(best, (c.position[i] - p).norm());
  EXPECT_LT(best, 1e-9);
}

TEST(ClosedForm, BearingsGiveExactlyOneCandidate) {
  const Vec2 p = table1_position(5);
  const Problem problem = make_problem(MeasurementModel::bearings, {nominal_slot(0), nominal_slot(1), nominal_slot(3)}, p, 1.1);
  Triple t;
  ASSERT_TRUE(choose_triple(problem, t));
  const Candidates c = closed_form_candidates(problem, t, ClosedFormKind::inscribed_circles);
  ASSERT_EQ(c.count, 1);
  EXPECT_LT((c.position[0] - p).norm(), 1e-9);
}

}  // namespace
}  // namespace swarm::positioning
