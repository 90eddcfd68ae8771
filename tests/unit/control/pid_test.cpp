// Discrete PID (seed eq. (22)): step response on a simple plant, the anti-windup bound, and the
// flight controller's sign conventions.
#include "swarm/control/flight_controller.hpp"
#include "swarm/control/pid.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace swarm::control {
namespace {

// A first-order plant with a constant disturbance, x(k+1) = x(k) + 0.1 (u - 0.5): proportional
// control alone leaves a steady error; the integral term removes it.
double final_error(PidGains gains, double* overshoot) {
  DiscretePid pid(gains);
  double x = 0.0;
  *overshoot = 0.0;
  for (int k = 0; k < 2000; ++k) {
    x += 0.1 * (pid.update(1.0 - x) - 0.5);
    *overshoot = std::max(*overshoot, x - 1.0);
  }
  return 1.0 - x;
}

TEST(DiscretePid, StepResponseSettlesOnTheSetPointDespiteADisturbance) {
  double overshoot = 0.0;
  EXPECT_NEAR(final_error({1.0, 0.0, 0.0, 1e9, 1e9}, &overshoot), 0.5, 1e-6) << "P alone: steady error 0.5/k_p";
  EXPECT_NEAR(final_error({1.0, 0.02, 0.5, 1e9, 1e9}, &overshoot), 0.0, 1e-4);
  EXPECT_LT(overshoot, 0.3);
}

TEST(DiscretePid, ProportionalIntegralDerivativeTermsAreSeedEq22) {
  DiscretePid pid({2.0, 0.5, 3.0, 1e9, 1e9});
  EXPECT_DOUBLE_EQ(pid.update(1.0), 2.0 * 1.0 + 0.5 * 1.0 + 3.0 * 0.0);  // no derivative on the first step
  EXPECT_DOUBLE_EQ(pid.update(3.0), 2.0 * 3.0 + 0.5 * 4.0 + 3.0 * 2.0);
}

TEST(DiscretePid, IntegralIsBoundedWhileTheOutputSaturates) {
  DiscretePid pid({0.0, 1.0, 0.0, 5.0, 2.0});
  for (int k = 0; k < 1000; ++k) EXPECT_LE(std::abs(pid.update(10.0)), 2.0);
  EXPECT_DOUBLE_EQ(pid.integral(), 5.0) << "clamped, not 10 000";
  // After the error reverses, the clamp lets the output recover within a few steps.
  int steps = 0;
  while (pid.update(-10.0) > 0.0 && steps < 100) ++steps;
  EXPECT_LE(steps, 1);
}

TEST(FlightController, WithoutAFixOrCorrectionFollowersCopyTheLeader) {
  FlightGains g;
  g.correction = false;
  FlightController c(Formation::hexagon(50), g);
  const FlightCommand cmd = c.step(2, {10, 0.2, 12, 0.1, 0.05});
  EXPECT_EQ(cmd.speed_mps, 12);
  EXPECT_EQ(cmd.yaw_rate_rad_s, 0.05);
}

}  // namespace
}  // namespace swarm::control
