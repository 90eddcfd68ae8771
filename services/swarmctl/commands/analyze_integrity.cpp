// swarmctl analyze integrity: every estimate of seeded runs against the truth (the Stanford diagram).
#include "command.hpp"
#include "integrity_command.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_analyze_integrity(CLI::App& analyze) {
  struct Options {
    IntegrityOptions integrity;
    std::uint64_t seed = 0;
    double outlier_fraction = 0, outlier_deg = 0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = analyze.add_subcommand("integrity", "Every estimate of seeded runs against the truth: the Stanford diagram, availability, misleading rate");
  cmd->add_option("scenario", o->integrity.scenario_path, "Scenario file (Protobuf text format)")->required();
  cmd->add_option("--runs", o->integrity.runs, "Seeded runs (seeds S, S+1, ...)")->capture_default_str()->check(CLI::Range(1, 100000));
  auto* seed = cmd->add_option("--seed", o->seed, "First seed (default: the scenario's)");
  auto* fraction = cmd->add_option("--outlier-fraction", o->outlier_fraction, "Override simulation.disturbance.outlier_fraction")->check(finite_range(0.0, 0.5));
  auto* deg = cmd->add_option("--outlier-deg", o->outlier_deg, "Override simulation.disturbance.outlier_deg")->check(finite_range(0.0, 90.0));
  cmd->add_option("--plot", o->integrity.plot_path, "Write the Stanford diagram as SVG");
  cmd->add_flag("--json", o->integrity.json, "One JSON object");
  return {{cmd, [o, seed, fraction, deg] {
             if (*seed) o->integrity.overrides.seed = o->seed;
             if (*fraction) o->integrity.overrides.outlier_fraction = o->outlier_fraction;
             if (*deg) o->integrity.overrides.outlier_deg = o->outlier_deg;
             return run_analyze_integrity(o->integrity, std::cout, std::cerr);
           }}};
}

}  // namespace swarm::cli
