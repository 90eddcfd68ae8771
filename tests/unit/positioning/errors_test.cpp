// Every error code of libpositioning, each from the input that should cause it.
#include "request_builder.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <numbers>

namespace swarm::positioning {
namespace {

using testing::nominal_slot;
using testing::RequestBuilder;
using testing::table1_position;

RequestBuilder fy02() { return std::move(RequestBuilder(table1_position(2)).known_slots({0, 1, 4}).prior(nominal_slot(2))); }

ErrorCode code_of(const LocateRequest& r) {
  const auto fix = locate(r);
  EXPECT_FALSE(fix.ok()) << "expected an error, got a fix at " << fix->position.transpose();
  return fix.ok() ? ErrorCode::invalid_input : fix.error().code;
}

TEST(Errors, NanAngleIsInvalidAngle) {
  LocateRequest r = fy02().angles();
  r.angles[1].rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(code_of(r), ErrorCode::invalid_angle);
  EXPECT_NE(locate(r).error().message.find("angle 1"), std::string::npos) << "message names the measurement";
}

TEST(Errors, InfiniteAndOutOfRangeAnglesAreInvalidAngle) {
  for (double bad : {std::numeric_limits<double>::infinity(), 0.0, -0.1, std::numbers::pi, 3.5}) {
    LocateRequest r = fy02().angles();
    r.angles[0].rad = bad;
    EXPECT_EQ(code_of(r), ErrorCode::invalid_angle) << bad;
  }
  LocateRequest b = fy02().bearings();
  b.bearings[2].rad = std::numeric_limits<double>::infinity();
  EXPECT_EQ(code_of(b), ErrorCode::invalid_angle);
  b.bearings[2].rad = 100.0;
  EXPECT_EQ(code_of(b), ErrorCode::invalid_angle);
}

TEST(Errors, MeasurementOfAnEmitterWithoutPositionIsUnknownEmitter) {
  LocateRequest r = fy02().angles();
  r.angles[2].b = 7;  // FY07 is not among the emitters
  EXPECT_EQ(code_of(r), ErrorCode::unknown_emitter);
  EXPECT_NE(locate(r).error().message.find("FY07"), std::string::npos);
}

TEST(Errors, AnonymousSignalWithoutCandidatesIsUnknownEmitter) {
  const LocateRequest r = RequestBuilder(table1_position(2)).known_slots({0, 1}).anonymous("s1", nominal_slot(4)).angles();
  EXPECT_EQ(code_of(r), ErrorCode::unknown_emitter);
}

TEST(Errors, TwoEmittersAreTooFew) {
  EXPECT_EQ(code_of(RequestBuilder(table1_position(2)).known_slots({0, 1}).angles()), ErrorCode::too_few_emitters);
  EXPECT_EQ(code_of(RequestBuilder(table1_position(2)).known_slots({0, 1}).bearings()), ErrorCode::too_few_emitters);
}

TEST(Errors, NoMeasurementsAreTooFew) {
  LocateRequest r = fy02().angles();
  r.angles.clear();
  EXPECT_EQ(code_of(r), ErrorCode::too_few_emitters);
}

TEST(Errors, OneAngleIsTooFew) {
  LocateRequest r = fy02().angles();
  r.angles.resize(1);
  EXPECT_EQ(code_of(r), ErrorCode::too_few_emitters);
}

TEST(Errors, MoreSignalsThanCandidatesIsTooFew) {
  const LocateRequest r = RequestBuilder(table1_position(2))
                              .known_slots({0, 1})
                              .anonymous("s1", nominal_slot(4))
                              .anonymous("s2", nominal_slot(6))
                              .candidate_slots({4})
                              .angles();
  EXPECT_EQ(code_of(r), ErrorCode::too_few_emitters);
}

TEST(Errors, TwoEmittersAtOnePlaceAreCoincident) {
  LocateRequest r = fy02().angles();
  r.emitters[2].position = r.emitters[1].position;
  EXPECT_EQ(code_of(r), ErrorCode::coincident_emitters);
}

TEST(Errors, ReceiverOnTheCircleThroughTheEmittersIsDegenerate) {
  // FY07 on the 100 m circle through FY01, FY03, FY05: the inscribed-angle circles coincide.
  for (const LocateRequest& r : {RequestBuilder(nominal_slot(7)).known_slots({1, 3, 5}).angles(),
                                 RequestBuilder(nominal_slot(7), 0.4).known_slots({1, 3, 5}).bearings()})
    EXPECT_EQ(code_of(r), ErrorCode::degenerate_geometry);
}

TEST(Errors, ReceiverNearlyOnTheCircleIsDegenerateNotSilentlyWrong) {
  // 1 µm off the circle: the closed form still intersects, but the fix is not observable.
  const Vec2 p = nominal_slot(7) * (1.0 + 1e-8);
  const auto fix = locate(RequestBuilder(p).known_slots({1, 3, 5}).prior(nominal_slot(7)).angles());
  if (fix) {
    EXPECT_LT((fix->position - p).norm(), 1e-3);
  } else {
    EXPECT_EQ(fix.error().code, ErrorCode::degenerate_geometry);
  }
}

TEST(Errors, IterationBudgetTooSmallIsNoConvergence) {
  // A noisy fix needs several LM iterations; a budget of one cannot finish.
  LocateRequest r = fy02().sigma(1e-3).angles();
  r.angles[0].rad += 0.01;
  r.options.max_iterations = 1;
  EXPECT_EQ(code_of(r), ErrorCode::no_convergence);
  r.options.max_iterations = 50;
  EXPECT_TRUE(locate(r).ok());
}

TEST(Errors, MirrorImagesWithoutPriorAreAmbiguousPosition) {
  // Unsigned angles from FY01 to FY00, FY03, FY05: a second position, near (-94.5, 34.2), sees the
  // same three angles.
  RequestBuilder b(table1_position(1));
  b.known(0, table1_position(0)).known(3, table1_position(3)).known(5, table1_position(5));
  EXPECT_EQ(code_of(b.angles()), ErrorCode::ambiguous_position);
  // The prior (its own slot) decides.
  const auto with_prior = locate(b.prior(nominal_slot(1)).angles());
  ASSERT_TRUE(with_prior.ok()) << with_prior.error().message;
  EXPECT_LT((with_prior->position - table1_position(1)).norm(), 1e-9);
}

TEST(Errors, OneExtraAnonymousEmitterWithoutPriorIsAmbiguousAssignment) {
  const LocateRequest r = RequestBuilder(table1_position(2))
                              .known_slots({0, 1})
                              .anonymous("s1", nominal_slot(4))
                              .candidate_slots({3, 4, 5, 6, 7, 8, 9})
                              .sigma(1e-6)
                              .angles();
  EXPECT_EQ(code_of(r), ErrorCode::ambiguous_assignment);
}

TEST(Errors, StructuralMistakesAreInvalidInput) {
  LocateRequest both = fy02().angles();
  both.bearings = fy02().bearings().bearings;
  EXPECT_EQ(code_of(both), ErrorCode::invalid_input);

  LocateRequest self = fy02().angles();
  self.angles[0].b = self.angles[0].a;
  EXPECT_EQ(code_of(self), ErrorCode::invalid_input);

  LocateRequest twice = fy02().angles();
  twice.emitters.push_back(twice.emitters[0]);
  EXPECT_EQ(code_of(twice), ErrorCode::invalid_input);

  for (double sigma : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    LocateRequest bad_sigma = fy02().angles();
    bad_sigma.sigma_rad = sigma;
    EXPECT_EQ(code_of(bad_sigma), ErrorCode::invalid_input);
  }
}

TEST(Errors, EveryCodeHasAStableName) {
  EXPECT_EQ(to_string(ErrorCode::invalid_angle), "invalid_angle");
  EXPECT_EQ(to_string(ErrorCode::unknown_emitter), "unknown_emitter");
  EXPECT_EQ(to_string(ErrorCode::too_few_emitters), "too_few_emitters");
  EXPECT_EQ(to_string(ErrorCode::coincident_emitters), "coincident_emitters");
  EXPECT_EQ(to_string(ErrorCode::degenerate_geometry), "degenerate_geometry");
  EXPECT_EQ(to_string(ErrorCode::no_convergence), "no_convergence");
  EXPECT_EQ(to_string(ErrorCode::ambiguous_assignment), "ambiguous_assignment");
  EXPECT_EQ(to_string(ErrorCode::ambiguous_position), "ambiguous_position");
  EXPECT_EQ(to_string(ErrorCode::invalid_input), "invalid_input");
}

}  // namespace
}  // namespace swarm::positioning
