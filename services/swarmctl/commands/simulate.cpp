// swarmctl simulate: a scenario offline (the simulator holds the truth).
#include "command.hpp"
#include "overrides.hpp"
#include "simulate_command.hpp"

#include "swarm/control/emitter_policy.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_simulate(CLI::App& app) {
  struct Options {
    SimulateOptions sim;
    Overrides overrides;
    std::string estimation, policy;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("simulate", "Run a scenario offline (the simulator holds the truth)");
  cmd->add_option("scenario", o->sim.scenario_path, "Scenario file (Protobuf text format)")->required();
  cmd->add_flag("--json", o->sim.json, "One JSON object per round, then a summary");
  cmd->add_option("--plot", o->sim.plot_path, "Write an SVG of trajectories and error per round");
  cmd->add_option("--runs", o->sim.runs, "Monte Carlo: this many seeded runs (seeds S, S+1, ...)")->check(CLI::Range(1, 100000));
  o->overrides.add_to(*cmd, {.sigma = true, .outliers = true});
  cmd->add_option("--estimation", o->estimation, "cooperative | individual")->check(CLI::IsMember({"cooperative", "individual"}));
  std::vector<std::string> policies;
  for (const auto& p : control::emitter_policies()) policies.emplace_back(p.name);
  cmd->add_option("--policy", o->policy, "Override the emitter policy: " + control::emitter_policy_names())->check(CLI::IsMember(policies));
  return {{cmd, [o] {
             o->overrides.apply(o->sim.overrides);
             if (!o->estimation.empty()) o->sim.overrides.individual = o->estimation == "individual";
             if (!o->policy.empty()) o->sim.overrides.policy = o->policy;
             return run_simulate(o->sim, std::cout, std::cerr);
           }}};
}

}  // namespace swarm::cli
