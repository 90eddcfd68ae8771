// swarmctl analyze integrity: every estimate of seeded runs against the truth (the Stanford diagram).
#include "command.hpp"
#include "integrity_command.hpp"
#include "overrides.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_analyze_integrity(CLI::App& analyze) {
  struct Options {
    IntegrityOptions integrity;
    Overrides overrides;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = analyze.add_subcommand("integrity", "Every estimate of seeded runs against the truth: the Stanford diagram, availability, misleading rate");
  cmd->add_option("scenario", o->integrity.scenario_path, "Scenario file (Protobuf text format)")->required();
  cmd->add_option("--runs", o->integrity.runs, "Seeded runs (seeds S, S+1, ...)")->capture_default_str()->check(CLI::Range(1, 100000));
  o->overrides.add_to(*cmd, {.outliers = true, .seed_help = "First seed (default: the scenario's)"});
  cmd->add_option("--plot", o->integrity.plot_path, "Write the Stanford diagram as SVG");
  cmd->add_flag("--json", o->integrity.json, "One JSON object");
  return {{cmd, [o] {
             o->overrides.apply(o->integrity.overrides);
             return run_analyze_integrity(o->integrity, std::cout, std::cerr);
           }}};
}

}  // namespace swarm::cli
