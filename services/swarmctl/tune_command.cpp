#include "tune_command.hpp"

#include "flight_report.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/positioning/percentile.hpp"
#include "swarm/control/flight_defaults.hpp"
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/sim/flight.hpp"

#include <fmt/format.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <ostream>
#include <thread>
#include <vector>

namespace swarm::cli {
namespace {

// One tunable number of the scenario's controller.
struct Parameter {
  std::string name;
  std::function<double(const scenario::Scenario&)> get;
  std::function<void(scenario::Scenario&, double)> set;
  double lower, upper;
};

std::vector<Parameter> parameters() {
  using S = scenario::Scenario;
  auto speed = [](S& s) { return s.mutable_mission()->mutable_controller()->mutable_speed_pid(); };
  auto heading = [](S& s) { return s.mutable_mission()->mutable_controller()->mutable_heading_pid(); };
  return {
      {"speed_pid.kp", [](const S& s) { return s.mission().controller().speed_pid().kp(); }, [=](S& s, double v) { speed(s)->set_kp(v); }, 0.02, 5},
      {"speed_pid.ki", [](const S& s) { return s.mission().controller().speed_pid().ki(); }, [=](S& s, double v) { speed(s)->set_ki(v); }, 0, 0.2},
      {"speed_pid.kd", [](const S& s) { return s.mission().controller().speed_pid().kd(); }, [=](S& s, double v) { speed(s)->set_kd(v); }, 0, 3},
      {"speed_pid.rate_weight", [](const S& s) { return s.mission().controller().speed_pid().rate_weight(); },
       [=](S& s, double v) { speed(s)->set_rate_weight(v); }, 0, 20},
      {"heading_pid.kp", [](const S& s) { return s.mission().controller().heading_pid().kp(); }, [=](S& s, double v) { heading(s)->set_kp(v); }, 0.005, 2},
      {"heading_pid.ki", [](const S& s) { return s.mission().controller().heading_pid().ki(); }, [=](S& s, double v) { heading(s)->set_ki(v); }, 0, 0.5},
      {"heading_pid.kd", [](const S& s) { return s.mission().controller().heading_pid().kd(); }, [=](S& s, double v) { heading(s)->set_kd(v); }, 0, 2},
      {"heading_pid.rate_weight", [](const S& s) { return s.mission().controller().heading_pid().rate_weight(); },
       [=](S& s, double v) { heading(s)->set_rate_weight(v); }, 0, 500},
      {"dead_reckoning_noise_m", [](const S& s) { return s.mission().controller().dead_reckoning_noise_m(); },
       [](S& s, double v) { s.mutable_mission()->mutable_controller()->set_dead_reckoning_noise_m(v); }, 0.005, 2},
      {"fix_noise_floor_m", [](const S& s) { return s.mission().controller().fix_noise_floor_m(); },
       [](S& s, double v) { s.mutable_mission()->mutable_controller()->set_fix_noise_floor_m(v); }, 0.02, 5},
      {"correct_below_m", [](const S& s) { return s.mission().controller().correct_below_m(); },
       [](S& s, double v) { s.mutable_mission()->mutable_controller()->set_correct_below_m(v); }, 0.05, 100},
      {"heading_smoothing", [](const S& s) { return s.mission().controller().heading_smoothing(); },
       [](S& s, double v) { s.mutable_mission()->mutable_controller()->set_heading_smoothing(v); }, 0.05, 1},
  };
}

// The flight targets, evaluated over the seeds.
struct Evaluation {
  double objective = 0.0;
  double rms_mean = 0.0, rms_p95 = 0.0, rms_worst = 0.0;
  int runs_beating_every_leg = 0;   // runs where the PID's peak is below no correction's on every leg
  int settle_misses = 0;            // (run, leg after the first) that do not settle within 10 s
  double worst_settle_s = 0.0;
};

constexpr double kSettleTarget_s = 10.0;

// One objective for the coordinate descent: the flight's RMS error, plus what every leg's peak
// exceeds 95 % of no correction's, plus how far each manoeuvre's settling overruns 8 s (10 s for
// "never"), averaged over seeds. The margins keep the tuned gains off the edges of the targets.
Evaluation evaluate(const scenario::Scenario& s, const std::vector<std::uint64_t>& seeds, const std::vector<sim::FlightResult>& none, int threads) {
  std::vector<sim::FlightResult> pid(seeds.size());
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (std::size_t k = static_cast<std::size_t>(t); k < seeds.size(); k += static_cast<std::size_t>(threads)) {
        sim::MissionOverrides o;
        o.seed = seeds[k];
        pid[k] = sim::run_flight_mission(s, o, true);
      }
    });
  for (auto& th : pool) th.join();
  Evaluation e;
  std::vector<double> rms;
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    const auto& p = pid[k];
    const auto& n = none[k];
    rms.push_back(p.rms_error_m);
    double j = p.rms_error_m;
    const bool beats = pid_beats_none_every_leg(p, n);
    for (std::size_t l = 0; l < p.legs.size(); ++l) {
      // The first leg starts from the initial deviation: there the PID must only not exceed it.
      j += 2.0 * std::max(0.0, p.legs[l].peak_rms_error_m - (l == 0 ? 1.0 : 0.95) * n.legs[l].peak_rms_error_m);
      if (l == 0) continue;
      const double settle = p.legs[l].settling_s.value_or(kSettleTarget_s + 10.0);
      j += 0.2 * std::max(0.0, settle - 0.8 * kSettleTarget_s);
      e.settle_misses += settle > kSettleTarget_s ? 1 : 0;
      e.worst_settle_s = std::max(e.worst_settle_s, settle);
    }
    e.runs_beating_every_leg += beats ? 1 : 0;
    e.objective += j / static_cast<double>(seeds.size());
  }
  std::sort(rms.begin(), rms.end());
  for (double r : rms) e.rms_mean += r / static_cast<double>(rms.size());
  e.rms_p95 = positioning::percentile(rms, 0.95);
  e.rms_worst = rms.back();
  return e;
}

std::string describe(const Evaluation& e, int runs) {
  return fmt::format("objective {:.4f}: RMS mean {:.3f} m, p95 {:.3f} m, worst {:.3f} m; PID beats none on every leg in {}/{} runs; "
                     "{} manoeuvres settle later than 10 s (worst {:.1f} s)",
                     e.objective, e.rms_mean, e.rms_p95, e.rms_worst, e.runs_beating_every_leg, runs, e.settle_misses, e.worst_settle_s);
}

}  // namespace

int run_tune(const TuneOptions& o, std::ostream& out, std::ostream& err) {
  // One set of gains for every scenario: each flies with them, the objective is the mean.
  std::vector<scenario::Scenario> flights;
  for (const std::string& path : o.scenario_paths) {
    scenario::Scenario s;
    if (const auto e = control::load_checked_scenario(path, s)) {
      err << "swarmctl tune: " << e->what() << "\n";
      return 2;
    }
    if (!s.mission().has_flight_plan()) {
      err << "swarmctl tune: " << path << " has no flight_plan: only flying scenarios have PID gains to tune\n";
      return 2;
    }
    // Tuning starts from the gains the scenario flies: its own, or the tuned defaults it leaves out.
    *s.mutable_mission()->mutable_controller() = control::flown_controller(s.mission().controller());
    flights.push_back(s);
  }
  if (flights.empty()) {
    err << "swarmctl tune: give at least one flying scenario\n";
    return 2;
  }
  scenario::Scenario gains = flights.front();  // the parameters live in its controller
  auto with_gains = [&](const scenario::Scenario& g) {
    std::vector<scenario::Scenario> tuned = flights;
    for (auto& f : tuned) *f.mutable_mission()->mutable_controller() = g.mission().controller();
    return tuned;
  };
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < o.seeds; ++k) seeds.push_back(o.first_seed + static_cast<std::uint64_t>(k));
  // No correction does not depend on the gains: once per scenario and seed.
  std::vector<std::vector<sim::FlightResult>> none(flights.size());
  for (std::size_t f = 0; f < flights.size(); ++f)
    for (std::uint64_t seed : seeds) {
      sim::MissionOverrides ov;
      ov.seed = seed;
      none[f].push_back(sim::run_flight_mission(flights[f], ov, false));
    }
  const int threads = std::max(1, o.threads);
  auto evaluate_all = [&](const scenario::Scenario& g, std::vector<Evaluation>* each = nullptr) {
    const auto fs = with_gains(g);
    Evaluation total;
    for (std::size_t f = 0; f < fs.size(); ++f) {
      const Evaluation e = evaluate(fs[f], seeds, none[f], threads);
      if (each) each->push_back(e);
      total.objective += e.objective / static_cast<double>(fs.size());
      total.rms_mean += e.rms_mean / static_cast<double>(fs.size());
      total.rms_p95 = std::max(total.rms_p95, e.rms_p95);
      total.rms_worst = std::max(total.rms_worst, e.rms_worst);
      total.runs_beating_every_leg += e.runs_beating_every_leg;
      total.settle_misses += e.settle_misses;
      total.worst_settle_s = std::max(total.worst_settle_s, e.worst_settle_s);
    }
    return total;
  };
  const int runs = o.seeds * static_cast<int>(flights.size());
  Evaluation best = evaluate_all(gains);
  out << fmt::format("start  {}\n", describe(best, runs)) << std::flush;
  // Coordinate descent: each parameter in turn tries a set of multiples (and zero where zero is
  // allowed); the best move is kept; the steps shrink when a pass finds nothing.
  std::vector<double> factors{0.5, 0.7, 1.4, 2.0};
  for (int pass = 1; pass <= o.passes; ++pass) {
    bool improved = false;
    for (const Parameter& p : parameters()) {
      const double now = p.get(gains);
      std::vector<double> candidates;
      for (double f : factors) candidates.push_back(std::clamp(now * f, p.lower, p.upper));
      if (now == 0.0 && p.lower == 0.0) candidates = {p.upper * 0.01, p.upper * 0.05, p.upper * 0.2};
      if (p.lower == 0.0 && now != 0.0) candidates.push_back(0.0);
      double best_value = now;
      for (double v : candidates) {
        if (v == now) continue;
        scenario::Scenario trial = gains;
        p.set(trial, v);
        const Evaluation e = evaluate_all(trial);
        if (e.objective < best.objective - 1e-6) {
          best = e;
          best_value = v;
        }
      }
      if (best_value != now) {
        p.set(gains, best_value);
        improved = true;
        out << fmt::format("pass {} {} = {:.6g}: {}\n", pass, p.name, best_value, describe(best, runs)) << std::flush;
      }
    }
    if (!improved) factors = {0.8, 0.9, 1.1, 1.25};
  }
  std::string text;
  google::protobuf::TextFormat::Printer printer;
  printer.SetInitialIndentLevel(1);
  printer.PrintToString(gains.mission().controller(), &text);
  out << "tuned controller (seeds " << o.first_seed << ".." << o.first_seed + static_cast<std::uint64_t>(o.seeds) - 1 << "):\ncontroller {\n"
      << text << "}\n";
  std::vector<Evaluation> each;
  best = evaluate_all(gains, &each);
  bool met = true;
  for (std::size_t f = 0; f < flights.size(); ++f) {
    out << o.scenario_paths[f] << ": " << describe(each[f], o.seeds) << "\n";
    met = met && each[f].rms_mean <= 1.5 && each[f].runs_beating_every_leg == o.seeds && each[f].settle_misses == 0;
  }
  return met ? 0 : 1;
}

}  // namespace swarm::cli
