// libFuzzer: scenario text through the parser and the validation, and a valid one into the
// formation and the controller's configuration the services build from it.
#include "swarm/control/scenario_config.hpp"
#include "swarm/scenario/scenario_file.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  swarm::scenario::Scenario s;
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (swarm::control::parse_checked_scenario(text, "fuzz.textproto", s)) return 0;  // refused, with a reason
  const swarm::control::Formation formation = swarm::control::formation_from_spec(s.mission().formation());
  // What the loader accepted builds: the emitter policy too.
  (void)swarm::control::make_emitter_policy(s.mission().emitter_policy().name(), formation, {});
  (void)swarm::control::adjustment_config(s.mission());
  (void)swarm::control::flight_gains(s.mission());
  (void)swarm::control::integrity_params(s.mission());
  if (formation.ids().empty()) std::abort();  // a scenario that validates has drones
  return 0;
}
