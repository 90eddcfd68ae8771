// swarmctl simulate: a scenario offline (the simulator holds the truth).
#include "command.hpp"
#include "simulate_command.hpp"

#include "swarm/control/emitter_policy.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_simulate(CLI::App& app) {
  struct Options {
    SimulateOptions sim;
    std::uint64_t seed = 0;
    double sigma_deg = 0, outlier_fraction = 0, outlier_deg = 0;
    std::string estimation, policy;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("simulate", "Run a scenario offline (the simulator holds the truth)");
  cmd->add_option("scenario", o->sim.scenario_path, "Scenario file (Protobuf text format)")->required();
  cmd->add_flag("--json", o->sim.json, "One JSON object per round, then a summary");
  cmd->add_option("--plot", o->sim.plot_path, "Write an SVG of trajectories and error per round");
  cmd->add_option("--runs", o->sim.runs, "Monte Carlo: this many seeded runs (seeds S, S+1, ...)")->check(CLI::Range(1, 100000));
  auto* seed = cmd->add_option("--seed", o->seed, "Random seed (default: the scenario's)");
  auto* sigma = cmd->add_option("--sigma-deg", o->sigma_deg, "Override the bearing noise σ (degrees)")->check(finite_range(0.0, 10.0));
  auto* fraction = cmd->add_option("--outlier-fraction", o->outlier_fraction, "Override the sensor's gross-error rate (simulation.disturbance.outlier_fraction)")
                       ->check(finite_range(0.0, 0.5));
  auto* deg = cmd->add_option("--outlier-deg", o->outlier_deg, "Override the gross errors' size, uniform in ± this (simulation.disturbance.outlier_deg)")
                  ->check(finite_range(0.0, 90.0));
  cmd->add_option("--estimation", o->estimation, "cooperative | individual")->check(CLI::IsMember({"cooperative", "individual"}));
  std::vector<std::string> policies;
  for (const auto& p : control::emitter_policies()) policies.emplace_back(p.name);
  cmd->add_option("--policy", o->policy, "Override the emitter policy: " + control::emitter_policy_names())->check(CLI::IsMember(policies));
  return {{cmd, [o, seed, sigma, fraction, deg] {
             if (*seed) o->sim.overrides.seed = o->seed;
             if (*sigma) o->sim.overrides.sigma_deg = o->sigma_deg;
             if (*fraction) o->sim.overrides.outlier_fraction = o->outlier_fraction;
             if (*deg) o->sim.overrides.outlier_deg = o->outlier_deg;
             if (!o->estimation.empty()) o->sim.overrides.individual = o->estimation == "individual";
             if (!o->policy.empty()) o->sim.overrides.policy = o->policy;
             return run_simulate(o->sim, std::cout, std::cerr);
           }}};
}

}  // namespace swarm::cli
