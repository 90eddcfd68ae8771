// Seeded Monte Carlo: at σ = 0.1° the maximum-likelihood fix is efficient, i.e. its RMSE is within
// 5 % of the Cramér-Rao bound. 20 000 trials put the RMSE estimate's own spread near 0.4 %, so the
// 5 % band is a real test of efficiency and not of luck.
#include "contest_geometry.hpp"
#include "swarm/positioning/crlb.hpp"
#include "swarm/positioning/geometry.hpp"
#include "swarm/positioning/locate.hpp"

#include <gtest/gtest.h>

#include <random>

namespace swarm::positioning {
namespace {

using testing::deg;
using testing::nominal_slot;

struct Trial {
  MeasurementModel model;
  int receiver;
  std::vector<int> emitters;
};

struct Outcome {
  double rmse_m = 0.0;
  double crlb_m = 0.0;
  double bias_m = 0.0;
  double mean_reported_rmse_m = 0.0;  // sqrt(trace(cov)) the fix reports
  int failures = 0;
};

Outcome run(const Trial& t, int trials, std::uint64_t seed) {
  const double sigma = deg(0.1);
  const Vec2 p = nominal_slot(t.receiver);
  const double heading = 0.25;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);

  LocateRequest base;
  std::vector<Vec2> positions;
  for (int id : t.emitters) {
    base.emitters.push_back({id, nominal_slot(id)});
    positions.push_back(nominal_slot(id));
  }
  base.prior = Prior{p, 20.0};
  base.sigma_rad = sigma;

  Outcome out;
  Vec2 sum_err = Vec2::Zero();
  double sum_sq = 0.0, sum_reported = 0.0;
  int solved = 0;
  for (int k = 0; k < trials; ++k) {
    LocateRequest r = base;
    if (t.model == MeasurementModel::pair_angles) {
      for (std::size_t i = 0; i < positions.size(); ++i)
        for (std::size_t j = i + 1; j < positions.size(); ++j)
          r.angles.push_back({t.emitters[i], t.emitters[j], subtended_angle(p, positions[i], positions[j]) + noise(rng)});
    } else {
      for (std::size_t i = 0; i < positions.size(); ++i)
        r.bearings.push_back({t.emitters[i], wrap_angle(bearing_to(p, positions[i]) - heading + noise(rng))});
    }
    const auto fix = locate(r);
    if (!fix) {
      ++out.failures;
      continue;
    }
    const Vec2 err = fix->position - p;
    sum_err += err;
    sum_sq += err.squaredNorm();
    sum_reported += std::sqrt(fix->covariance.trace());
    ++solved;
  }
  const Problem geometry = make_problem(t.model, positions, p);
  out.crlb_m = crlb(geometry, p, sigma)->rmse_m;
  out.rmse_m = std::sqrt(sum_sq / solved);
  out.bias_m = (sum_err / solved).norm();
  out.mean_reported_rmse_m = sum_reported / solved;
  return out;
}

void expect_efficient(const Outcome& o) {
  EXPECT_EQ(o.failures, 0);
  EXPECT_NEAR(o.rmse_m / o.crlb_m, 1.0, 0.05) << "RMSE " << o.rmse_m << " m vs CRLB " << o.crlb_m << " m";
  EXPECT_LT(o.bias_m, 0.05 * o.crlb_m) << "bias " << o.bias_m << " m";
  // The covariance each fix reports is the bound at its own estimate: close to the bound at truth.
  EXPECT_NEAR(o.mean_reported_rmse_m / o.crlb_m, 1.0, 0.05);
  std::printf("RMSE %.4f m, CRLB %.4f m, ratio %.4f, bias %.4f m\n", o.rmse_m, o.crlb_m, o.rmse_m / o.crlb_m, o.bias_m);
}

TEST(MonteCarlo, PairAnglesFy02FromFy00Fy01Fy04ReachTheCrlb) {
  expect_efficient(run({MeasurementModel::pair_angles, 2, {0, 1, 4}}, 20000, 20221));
}

TEST(MonteCarlo, BearingsFy05FromFy00Fy01Fy03Fy07ReachTheCrlb) {
  expect_efficient(run({MeasurementModel::bearings, 5, {0, 1, 3, 7}}, 20000, 20222));
}

TEST(MonteCarlo, PairAnglesFy06FromFourEmittersReachTheCrlb) {
  expect_efficient(run({MeasurementModel::pair_angles, 6, {0, 1, 3, 8}}, 20000, 20223));
}

}  // namespace
}  // namespace swarm::positioning
