// swarmctl analyze: the analyses backed by exhaustive evidence, one subcommand (and file) each.
#include "command.hpp"

namespace swarm::cli {

std::vector<Command> add_analyze(CLI::App& app) {
  auto* analyze = app.add_subcommand("analyze", "Analyses backed by exhaustive evidence");
  analyze->require_subcommand(1);
  std::vector<Command> out;
  for (auto add : {add_analyze_unknown_emitters, add_analyze_bound, add_analyze_integrity, add_analyze_emissions})
    for (Command& c : add(*analyze)) out.push_back(std::move(c));
  return out;
}

}  // namespace swarm::cli
