#include "overrides.hpp"

#include "command.hpp"

namespace swarm::cli {

void Overrides::add_to(CLI::App& cmd, const OverrideOptions& which) {
  if (which.seed) seed_opt_ = cmd.add_option("--seed", seed_, which.seed_help);
  if (which.sigma) sigma_opt_ = cmd.add_option("--sigma-deg", sigma_deg_, "Override the bearing noise σ (degrees)")->check(finite_range(0.0, 10.0));
  if (which.outliers) {
    fraction_opt_ = cmd.add_option("--outlier-fraction", outlier_fraction_,
                                   "Override the sensor's gross-error rate (simulation.disturbance.outlier_fraction)")
                        ->check(finite_range(0.0, 0.5));
    deg_opt_ = cmd.add_option("--outlier-deg", outlier_deg_, "Override the gross errors' size, uniform in ± this (simulation.disturbance.outlier_deg)")
                   ->check(finite_range(0.0, 90.0));
  }
  if (which.rounds) rounds_opt_ = cmd.add_option("--rounds", rounds_, which.rounds_help)->check(CLI::Range(1, 10000));
}

void Overrides::apply(sim::MissionOverrides& out) const {
  auto given = [](const CLI::Option* o) { return o && o->count() > 0; };
  if (given(seed_opt_)) out.seed = seed_;
  if (given(sigma_opt_)) out.sigma_deg = sigma_deg_;
  if (given(fraction_opt_)) out.outlier_fraction = outlier_fraction_;
  if (given(deg_opt_)) out.outlier_deg = outlier_deg_;
  if (given(rounds_opt_)) out.max_rounds = rounds_;
}

}  // namespace swarm::cli
