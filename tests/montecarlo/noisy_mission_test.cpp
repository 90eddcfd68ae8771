// Estimation at the information limit, σ = 0.1°, seeded runs: the smoother's final error
// against the multi-round Cramér-Rao bound, the CRLB policy against the fixed rotation, and outliers.
// Release build only (label "montecarlo"): statistical acceptance tests, not unit tests. The numbers
// in the comments are what these runs measured; the margins are what a real regression would break.
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/sim/bound.hpp"
#include "swarm/sim/flight.hpp"
#include "swarm/sim/integrity_tally.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/sim/mission.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace swarm::sim {
namespace {

scenario::Scenario scenario_named(const std::string& name) {
  scenario::Scenario s;
  EXPECT_FALSE(scenario::load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".textproto", s).has_value());
  return s;
}

struct Stats {
  double mean = 0, worst = 0;
  double worst_bound_ratio = 0;  // max over drones of RMSE over the runs / RMS of its bound
  int outliers = 0;
  int pushed_away = 0;  // drone-rounds moved away from the slot by more than 3σ of the fix that moved them
};

Stats measure(const std::string& name, int n, const MissionOverrides& base) {
  const scenario::Scenario s = scenario_named(name);
  Stats st;
  std::map<int, double> error_sq, bound_sq;
  for (int k = 0; k < n; ++k) {
    MissionOverrides o = base;
    if (!o.sigma_deg && s.mission().noise().bearing_sigma_deg() == 0) o.sigma_deg = 0.1;
    o.seed = s.simulation().seed() + static_cast<std::uint64_t>(k);
    const MissionResult m = run_adjustment_mission(s, o);
    const double final_max = m.rounds.back().score.max_slot_error_m;
    st.mean += final_max / n;
    st.worst = std::max(st.worst, final_max);
    for (const auto& [id, b] : mission_bound(s, m, o).rmse_m) {
      const double e = (m.rounds.back().positions.at(id) - *m.formation.slot(id)).norm();
      error_sq[id] += e * e;
      bound_sq[id] += b * b;
    }
    for (std::size_t r = 2; r < m.rounds.size(); ++r) {
      st.outliers += m.rounds[r].outliers;
      for (const auto& [id, sigma] : m.rounds[r].fix_sigma_m) {
        const double before = (m.rounds[r - 1].positions.at(id) - *m.formation.slot(id)).norm();
        const double after = (m.rounds[r].positions.at(id) - *m.formation.slot(id)).norm();
        st.pushed_away += after - before > 3.0 * sigma ? 1 : 0;
      }
    }
  }
  for (const auto& [id, e] : error_sq) st.worst_bound_ratio = std::max(st.worst_bound_ratio, std::sqrt(e / bound_sq.at(id)));
  std::printf("%s (%d runs): mean final max slot error %.4f m, worst %.4f m, worst RMSE/bound %.3f, outliers %d, pushed away %d\n",
              name.c_str(), n, st.mean, st.worst, st.worst_bound_ratio, st.outliers, st.pushed_away);
  return st;
}

// The same runs serve several tests: measured once.
Stats runs(const std::string& name, int n, MissionOverrides base = {}) {
  static std::map<std::tuple<std::string, int, std::string>, Stats> done;
  const auto key = std::make_tuple(name, n, base.policy.value_or(std::string()));
  if (const auto it = done.find(key); it != done.end()) return it->second;
  return done[key] = measure(name, n, base);
}

MissionOverrides fixed_schedule() {
  MissionOverrides o;
  o.policy = "fixed-schedule";
  return o;
}

TEST(InformationLimit, CumcmQ13ReachesTheMultiRoundBound) {
  const Stats st = runs("cumcm-q1-3", 200);
  EXPECT_LE(st.mean, 0.10);                // measured 0.0912 m
  EXPECT_LE(st.worst, 3.0 * st.mean);      // measured 0.181 m
  EXPECT_LE(st.worst_bound_ratio, 1.15);   // measured 1.03
}

TEST(InformationLimit, CrlbPolicyIsAtLeastAsGoodAsTheFixedRotationAtEqualEmissions) {
  // Both spend 4 emissions a round over the same rounds.
  for (const auto& [name, n] : {std::pair{"cumcm-q1-3", 200}, {"cumcm-q2-cone", 60}, {"hexagon", 60}}) {
    const Stats crlb = runs(name, n), fixed = runs(name, n, fixed_schedule());
    // Measured: cumcm-q1-3 0.090 against 0.116 m (200 runs); cone 0.054/0.062, hexagon 0.053/0.093 m (60).
    EXPECT_LE(crlb.mean, fixed.mean) << name;
  }
}

TEST(InformationLimit, OutliersAreGatedCountedAndCostAlmostNothing) {
  const Stats clean = runs("cumcm-q1-3", 200);
  const Stats dirty = runs("cumcm-q1-3-outliers", 200);  // σ 0.1°, 5 % of the angles off by up to ±10°
  EXPECT_LE(dirty.mean, 1.25 * clean.mean);  // measured 0.0920 against 0.0912 m (ungated: 7.46 m)
  EXPECT_LE(dirty.worst, 3.0 * dirty.mean);
  EXPECT_GT(dirty.outliers, 200 * 11);       // about 1.8 expected per round (36 angles, 5 %), some within the gate
  EXPECT_LE(dirty.pushed_away, clean.pushed_away + 2);
}

// Station keeping against drift (emission control): cumcm-q1-3-station drifts every untrusted drone
// 2 cm per axis per round period; for 40 periods after converging the swarm stays silent while every
// predicted error stays below 15 cm. The estimator must stay at the bound of the random walk
// (drift between the rounds, the periods after the last one), the prediction must hold, and most
// periods must be silent.
TEST(InformationLimit, StationKeepingEmitsOnlyWhenTheDriftCallsForIt) {
  const scenario::Scenario s = scenario_named("cumcm-q1-3-station");
  constexpr int kRuns = 100;
  std::map<int, double> error_sq, bound_sq;
  int periods = 0, emitting = 0;
  double predicted_worst = 0, final_mean = 0, prediction_gap = 0;
  for (int k = 0; k < kRuns; ++k) {
    MissionOverrides o;
    o.seed = s.simulation().seed() + static_cast<std::uint64_t>(k);
    const MissionResult m = run_adjustment_mission(s, o);
    ASSERT_TRUE(m.converged) << "seed " << *o.seed;
    periods += m.rounds.back().round;
    for (const RoundRecord& r : m.rounds) emitting += r.emitters.empty() ? 0 : 1;
    predicted_worst = std::max(predicted_worst, m.predicted_max_m);
    final_mean += m.rounds.back().score.max_slot_error_m / kRuns;
    const MissionBound bound = mission_bound(s, m, o);
    ASSERT_EQ(bound.rmse_m.size(), 8u) << "seed " << *o.seed;
    prediction_gap = std::max(prediction_gap, std::abs(m.predicted_max_m - bound.max_m));
    for (const auto& [id, b] : bound.rmse_m) {
      const double e = (m.rounds.back().positions.at(id) - *m.formation.slot(id)).norm();
      error_sq[id] += e * e;
      bound_sq[id] += b * b;
    }
  }
  double worst_ratio = 0;
  for (const auto& [id, e] : error_sq) worst_ratio = std::max(worst_ratio, std::sqrt(e / bound_sq.at(id)));
  std::printf("cumcm-q1-3-station (%d runs): %d periods, %d with a round (%.1f %%), final max slot error mean %.4f m, "
              "predicted worst %.4f m (off the bound by at most %.2e m), worst RMSE/bound %.3f\n",
              kRuns, periods, emitting, 100.0 * emitting / periods, final_mean, predicted_worst, prediction_gap, worst_ratio);
  EXPECT_LT(predicted_worst, 0.15);         // the target holds at the end of every run (measured 0.1440 m)
  EXPECT_LT(prediction_gap, 2e-3);          // the controller's own prediction is the bound (measured 1.65e-4 m)
  EXPECT_LE(worst_ratio, 1.15);             // measured 1.034
  EXPECT_LE(4 * emitting, periods);         // at most a quarter of the periods with a round (measured 18.6 %)
}

}  // namespace
}  // namespace swarm::sim

namespace swarm::sim {
namespace {

// Flying scenarios over 50 seeds (1..50) with their noise and attitude jitter: the PID must beat no
// correction on every leg after the first (the first starts from the initial deviation, see
// flight_report.cpp), never rise above that deviation on the first, keep the flight's RMS error low
// and settle after every manoeuvre within 10 s.
struct FlightStats {
  double rms_mean = 0;
  int later_legs_beaten = 0, later_legs = 0, settle_misses = 0, first_leg_not_above = 0;
  double first_leg_excess_m = 0;  // the most the first leg's peak rose above no correction's
};

FlightStats fly_seeds(const std::string& name, const MissionOverrides& noise = {}) {
  scenario::Scenario s;
  EXPECT_FALSE(scenario::load_scenario(std::string(SWARM_SOURCE_DIR) + "/scenarios/" + name + ".textproto", s).has_value());
  FlightStats st;
  for (int k = 1; k <= 50; ++k) {
    MissionOverrides o = noise;
    o.seed = static_cast<std::uint64_t>(k);
    const FlightResult pid = run_flight_mission(s, o, true), none = run_flight_mission(s, o, false);
    st.rms_mean += pid.rms_error_m / 50;
    st.first_leg_not_above += pid.legs[0].peak_rms_error_m <= none.legs[0].peak_rms_error_m + 1e-9 ? 1 : 0;
    st.first_leg_excess_m = std::max(st.first_leg_excess_m, pid.legs[0].peak_rms_error_m - none.legs[0].peak_rms_error_m);
    for (std::size_t l = 1; l < pid.legs.size(); ++l) {
      ++st.later_legs;
      st.later_legs_beaten += pid.legs[l].peak_rms_error_m < none.legs[l].peak_rms_error_m ? 1 : 0;
      st.settle_misses += pid.legs[l].settling_s.value_or(1e9) > 10.0 ? 1 : 0;
    }
  }
  std::printf("%s: RMS mean %.3f m; later legs beaten %d/%d; manoeuvres settling after 10 s: %d; first leg not above no correction: %d/50 "
              "(at most %.4f m above)\n",
              name.c_str(), st.rms_mean, st.later_legs_beaten, st.later_legs, st.settle_misses, st.first_leg_not_above, st.first_leg_excess_m);
  return st;
}

// The followers' filter carries each fix's dependence on its emitters (flight_controller.hpp):
// without it the first fixes, against emitters believed on their slots, can be off by metres and the
// first leg rises above no correction (docs/results/2026-12-22-flight.md).
TEST(NoisyFlight, FlightPidOverFiftySeeds) {
  const FlightStats st = fly_seeds("flight-pid");
  EXPECT_LT(st.rms_mean, 0.35);  // measured 0.314 m (the target: 1.5 m)
  EXPECT_EQ(st.later_legs_beaten, st.later_legs);
  EXPECT_EQ(st.settle_misses, 0);
  // The formation is corrected as one: no run's first leg rises above no correction's.
  EXPECT_EQ(st.first_leg_not_above, 50);
}

// 5 % of the bearings off by up to ±10°, refused by the fixes' own residual test and the filter's
// innovation test (docs/results/2026-12-25-integrity.md has the flight without them).
// Measured: 0.375 m (1.19× clean), 0.733 m (1.06×), every leg beaten in 50/50 both.
TEST(NoisyFlight, OutliersAreRefusedAndBothFlightsStillBeatNoCorrectionOnEveryLeg) {
  MissionOverrides outliers;
  outliers.outlier_fraction = 0.05;
  outliers.outlier_deg = 10.0;
  for (const auto& [name, clean_rms] : {std::pair<const char*, double>{"flight-pid", 0.315}, {"flight-circle", 0.690}}) {
    const FlightStats st = fly_seeds(name, outliers);
    EXPECT_LE(st.rms_mean, 1.5 * clean_rms) << name;
    EXPECT_EQ(st.later_legs_beaten, st.later_legs) << name;
    EXPECT_EQ(st.first_leg_not_above, 50) << name;
  }
}

TEST(NoisyFlight, FlightCircleWithTheSameGainsOverFiftySeeds) {
  const FlightStats st = fly_seeds("flight-circle");
  EXPECT_LT(st.rms_mean, 0.76);  // measured 0.689 m
  EXPECT_EQ(st.later_legs_beaten, st.later_legs);
  EXPECT_EQ(st.settle_misses, 0);
  EXPECT_EQ(st.first_leg_not_above, 50);
}

// Navigation integrity: a thousand seeds per outlier scenario (σ = 0.1°, 5 % of the angles off by
// up to ±10°; the cone, the hexagon and the 16-drone circle were never tuned on). The tail is
// asserted, not only the mean: a single run with a drone moved on a faulty fix, or far beyond its
// level, hides in a mean (docs/results/2026-12-25-integrity.md has such seeds). Measured: worst
// 0.206 / 0.136 / 0.166 / 0.223 m, worst/mean 2.1-2.8, no misleading estimate in 480 000 (one
// unavailable one, not acted on, with its error above its level), worst error/level of an ok
// estimate 0.63, availability 83-90 %.
TEST(IntegrityTails, NoOutlierRunEndsADroneAMetreOffAndNoEstimateMisleads) {
  for (const char* name : {"cumcm-q1-3-outliers", "cone-outliers", "hexagon-outliers", "circle-16-outliers"}) {
    const scenario::Scenario s = scenario_named(name);
    const positioning::IntegrityParams params = control::integrity_params(s.mission());
    constexpr int kRuns = 1000;
    double mean = 0.0, worst = 0.0;
    IntegrityTally tally;
    for (int k = 0; k < kRuns; ++k) {
      MissionOverrides o;
      o.seed = s.simulation().seed() + static_cast<std::uint64_t>(k);
      const MissionResult m = run_adjustment_mission(s, o);
      const double final_max = m.rounds.back().score.max_slot_error_m;
      mean += final_max / kRuns;
      worst = std::max(worst, final_max);
      for (const RoundRecord& r : m.rounds) tally.add(r, params.alert_limit_m);
    }
    std::printf("%s (%d runs): mean %.4f m, worst %.4f m; %ld estimates, availability %.2f %%, %ld misleading, %ld alerts\n", name, kRuns,
                mean, worst, tally.estimates, 100.0 * tally.availability(), tally.misleading, tally.alerts);
    EXPECT_LT(worst, 1.0) << name;
    EXPECT_LE(worst, 3.0 * mean) << name;
    EXPECT_LE(static_cast<double>(tally.misleading), params.integrity_risk * static_cast<double>(tally.estimates)) << name;
    EXPECT_LE(tally.worst_error_over_pl, 0.8) << name;  // measured ≤ 0.64: the levels are not barely enough
    // Availability is below 99 % (the first rounds' levels exceed 5 % of the
    // spacing while the emitters are known to metres, and ~2 % of receiver rounds alert): asserted
    // where it stands, so that it can only rise.
    EXPECT_GE(tally.availability(), 0.83) << name;
  }
}

}  // namespace
}  // namespace swarm::sim
