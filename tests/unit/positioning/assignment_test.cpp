// Unknown emitter numbers (contest task 2): FY00 and FY01 emit with known numbers, plus anonymous
// signals whose slots the receiver must work out.
#include "request_builder.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <random>

namespace swarm::positioning {
namespace {

using testing::nominal_slot;
using testing::RequestBuilder;
using testing::table1_position;

// Receiver FY02 at its Table 1 position; emitters believed (and truly) at their nominal slots.
RequestBuilder fy02_hears(std::initializer_list<std::pair<const char*, int>> signals) {
  RequestBuilder b(table1_position(2), 0.7);
  b.known_slots({0, 1}).candidate_slots({3, 4, 5, 6, 7, 8, 9}).sigma(1e-6);
  for (const auto& [name, slot] : signals) b.anonymous(name, nominal_slot(slot));
  return b;
}

TEST(Assignment, OneExtraEmitterWithThePriorFindsItsNumber) {
  for (const LocateRequest& r : {fy02_hears({{"s1", 4}}).prior(nominal_slot(2)).angles(),
                                 fy02_hears({{"s1", 4}}).prior(nominal_slot(2)).bearings()}) {
    const auto fix = locate(r);
    ASSERT_TRUE(fix.ok()) << fix.error().message;
    EXPECT_EQ(fix->assignment.at("s1"), 4);
    EXPECT_LT((fix->position - table1_position(2)).norm(), 1e-9);
    EXPECT_EQ(fix->assignments_tried, 7u);
    // Other assignments fit the angles too; only the prior ruled them out. Say so.
    EXPECT_GT(fix->assignments_consistent, 1u);
    ASSERT_TRUE(fix->runner_up.has_value());
    EXPECT_NE(fix->runner_up->assignment.at("s1"), 4);
    EXPECT_TRUE(fix->runner_up->consistent);
    EXPECT_GT((fix->runner_up->position - nominal_slot(2)).norm(), 20.0) << "the runner-up lies outside the prior";
  }
}

TEST(Assignment, OneExtraEmitterWithoutPriorIsAmbiguous) {
  EXPECT_EQ(locate(fy02_hears({{"s1", 4}}).angles()).error().code, ErrorCode::ambiguous_assignment);
  // Three bearings, three unknowns: every assignment fits exactly.
  EXPECT_EQ(locate(fy02_hears({{"s1", 4}}).bearings()).error().code, ErrorCode::ambiguous_assignment);
}

TEST(Assignment, TwoExtraEmittersWithBearingsNeedNoPrior) {
  const auto fix = locate(fy02_hears({{"s1", 4}, {"s2", 7}}).bearings());
  ASSERT_TRUE(fix.ok()) << fix.error().message;
  EXPECT_EQ(fix->assignment.at("s1"), 4);
  EXPECT_EQ(fix->assignment.at("s2"), 7);
  EXPECT_LT((fix->position - table1_position(2)).norm(), 1e-9);
  EXPECT_NEAR(*fix->heading_rad, 0.7, 1e-9);
  EXPECT_EQ(fix->assignments_tried, 42u);
  EXPECT_EQ(fix->assignments_consistent, 1u);
  ASSERT_TRUE(fix->runner_up.has_value());
  EXPECT_FALSE(fix->runner_up->consistent);
  EXPECT_GT(*fix->ambiguity_margin, 1e6) << "the runner-up misses by far more than the noise";
}

TEST(Assignment, UnsignedAnglesCannotTellAFormationFromItsMirrorImage) {
  // Reflecting the plane across the FY00-FY01 line keeps FY00 and FY01 and every unsigned angle,
  // and maps slot k to slot 11 - k. So FY02 hearing FY04 and FY07 sees exactly what a receiver at
  // FY02's mirror image (FY09's side) would see hearing FY08 and FY05.
  const Vec2 p = table1_position(2);
  const Vec2 mirror(p.x(), -p.y());
  const auto here = fy02_hears({{"s1", 4}, {"s2", 7}}).angles();
  const auto there = RequestBuilder(mirror).known_slots({0, 1}).anonymous("s1", nominal_slot(7)).anonymous("s2", nominal_slot(4)).angles();
  ASSERT_EQ(here.angles.size(), there.angles.size());
  for (std::size_t i = 0; i < here.angles.size(); ++i) EXPECT_NEAR(here.angles[i].rad, there.angles[i].rad, 1e-12);
  // Hence two extra emitters are ambiguous with unsigned angles unless the prior picks the side.
  EXPECT_EQ(locate(here).error().code, ErrorCode::ambiguous_assignment);
  auto with_prior = fy02_hears({{"s1", 4}, {"s2", 7}}).prior(nominal_slot(2)).angles();
  const auto fix = locate(with_prior);
  ASSERT_TRUE(fix.ok()) << fix.error().message;
  EXPECT_EQ(fix->assignment, (Assignment{{"s1", 4}, {"s2", 7}}));
}

// Every receiver FY02..FY09 at its Table 1 position, every placement of `extra` anonymous emitters
// on the other circle slots. Returns how many were identified uniquely and correctly; a wrong unique
// answer fails the test outright.
int identified(int extra, bool bearings, bool prior) {
  int correct = 0;
  for (int receiver = 2; receiver <= 9; ++receiver) {
    std::vector<int> slots;
    for (int k = 2; k <= 9; ++k)
      if (k != receiver) slots.push_back(k);
    for (unsigned mask = 0; mask < (1u << slots.size()); ++mask) {
      if (std::popcount(mask) != extra) continue;
      RequestBuilder b(table1_position(receiver), -0.4);
      b.known_slots({0, 1}).sigma(1e-6);
      Assignment truth;
      for (std::size_t i = 0; i < slots.size(); ++i) {
        if (!(mask >> i & 1u)) continue;
        const std::string name = fmt::format("s{}", truth.size() + 1);
        truth[name] = slots[i];
        b.anonymous(name, nominal_slot(slots[i]));
      }
      for (int k : slots) b.candidate_slots({k});
      if (prior) b.prior(nominal_slot(receiver));
      const auto fix = locate(bearings ? b.bearings() : b.angles());
      if (!fix) {
        EXPECT_EQ(fix.error().code, ErrorCode::ambiguous_assignment) << fix.error().message;
        continue;
      }
      EXPECT_EQ(fix->assignment, truth) << "receiver FY0" << receiver << ": a unique answer must be the true one";
      correct += fix->assignment == truth;
    }
  }
  return correct;
}

TEST(Assignment, TwoExtraEmittersIdentifyEveryReceiverWithBearingsAlone) {
  EXPECT_EQ(identified(2, /*bearings=*/true, /*prior=*/false), 8 * 21);
}

TEST(Assignment, TwoExtraEmittersIdentifyEveryReceiverWithAnglesAndThePrior) {
  EXPECT_EQ(identified(2, /*bearings=*/false, /*prior=*/true), 8 * 21);
}

TEST(Assignment, OneExtraEmitterIdentifiesEveryReceiverOnlyWithThePrior) {
  EXPECT_EQ(identified(1, false, true), 8 * 7);
  EXPECT_LT(identified(1, false, false), 8 * 7 / 2) << "without the prior most cases must be reported ambiguous";
}

}  // namespace
}  // namespace swarm::positioning

namespace swarm::positioning {
namespace {

TEST(Assignment, NoisyBearingsStillIdentifyTwoExtraEmitters) {
  // σ = 0.1°, 2000 seeded rounds of FY02 hearing FY04 and FY07 anonymously, no prior.
  std::mt19937_64 rng(4242);
  std::normal_distribution<double> noise(0.0, testing::deg(0.1));
  int correct = 0, ambiguous = 0, wrong = 0;
  for (int k = 0; k < 2000; ++k) {
    LocateRequest r = fy02_hears({{"s1", 4}, {"s2", 7}}).sigma(testing::deg(0.1)).bearings();
    for (Bearing& b : r.bearings) b.rad += noise(rng);
    const auto fix = locate(r);
    if (!fix) {
      ASSERT_EQ(fix.error().code, ErrorCode::ambiguous_assignment) << fix.error().message;
      ++ambiguous;
    } else if (fix->assignment == Assignment{{"s1", 4}, {"s2", 7}}) {
      ++correct;
      EXPECT_LT((fix->position - table1_position(2)).norm(), 5.0);
    } else {
      ++wrong;
    }
  }
  std::printf("correct %d, ambiguous %d, wrong %d of 2000\n", correct, ambiguous, wrong);
  EXPECT_EQ(wrong, 0) << "the χ² gate must not let a wrong assignment through on its own";
  EXPECT_GE(correct, 1990);
}

}  // namespace
}  // namespace swarm::positioning
