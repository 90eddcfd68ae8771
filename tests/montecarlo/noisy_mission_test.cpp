// cumcm-q1-3 at σ = 0.1°, 200 seeded runs: the mean final max slot error must be below 1 m.
// Release build only (label "montecarlo"): it is a statistical acceptance test, not a unit test.
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/sim/mission.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace swarm::sim {
namespace {

TEST(NoisyMission, CumcmQ13MeanFinalMaxSlotErrorBelowOneMetre) {
  scenario::Scenario s;
  ASSERT_FALSE(scenario::load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/cumcm-q1-3.textproto", s).has_value());
  std::vector<double> finals;
  double crlb = 0;
  for (int k = 0; k < 200; ++k) {
    MissionOverrides o;
    o.sigma_deg = 0.1;
    o.seed = 2022 + static_cast<std::uint64_t>(k);
    const MissionResult m = run_adjustment_mission(s, o);
    finals.push_back(m.rounds.back().score.max_slot_error_m);
    crlb += m.final_crlb_max_m / 200;
  }
  double mean = 0;
  for (double f : finals) mean += f / 200;
  std::sort(finals.begin(), finals.end());
  std::printf("mean %.4f m, p95 %.4f m, worst %.4f m, one-round CRLB %.4f m\n", mean, finals[189], finals.back(), crlb);
  EXPECT_LT(mean, 1.0);
}

}  // namespace
}  // namespace swarm::sim
