// The one percentile: linear interpolation between the closest ranks (definition 7).
#include "swarm/positioning/percentile.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarm::positioning {
namespace {

TEST(Percentile, InterpolatesBetweenTheClosestRanks) {
  const std::vector<double> v{5, 1, 4, 2, 3};  // sorted 1..5, positions 0..4
  EXPECT_EQ(percentile(v, 0.0), 1.0);
  EXPECT_EQ(percentile(v, 1.0), 5.0);
  EXPECT_EQ(percentile(v, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.95), 4.8) << "h = 3.8: 4 + 0.8 (5 - 4)";
  EXPECT_DOUBLE_EQ(percentile({1, 2}, 0.5), 1.5) << "the median of an even count is the mean of the middle two";
  // NumPy's default gives these for 20 values 1..20: p95 = 19.05, p99 = 19.81.
  std::vector<double> twenty;
  for (int k = 20; k >= 1; --k) twenty.push_back(k);
  EXPECT_NEAR(percentile(twenty, 0.95), 19.05, 1e-12);
  EXPECT_NEAR(percentile(twenty, 0.99), 19.81, 1e-12);
}

TEST(Percentile, OneValueIsEveryPercentileAndNoneIsNaN) {
  EXPECT_EQ(percentile({7.5}, 0.0), 7.5);
  EXPECT_EQ(percentile({7.5}, 0.99), 7.5);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}

}  // namespace
}  // namespace swarm::positioning
