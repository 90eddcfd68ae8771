// swarm-positioning: measurements in, position estimates out; see positioning_service.hpp.
#include "positioning_service.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/service_main.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"swarm-positioning: bearing-only positioning of a SilentSwarm formation"};
  swarm::dds::CommonOptions common;
  swarm::dds::add_common_options(app, common);
  std::string scenario_path;
  int deadline_ms = 2000;
  app.add_option("--scenario", scenario_path, "scenario file (its formation, sensor model and estimation settings)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--round-deadline-ms", deadline_ms, "estimate a round with what has arrived this long after its schedule")
      ->capture_default_str()
      ->check(CLI::Range(10, 600000));
  CLI11_PARSE(app, argc, argv);
  return swarm::dds::run_service("swarm-positioning", common, [&](swarm::dds::StopHook& stop) {
    const swarm::scenario::Mission s = swarm::dds::load_mission_or_throw(scenario_path);
    swarm::positioning_service::PositioningOptions o;
    o.domain = swarm::dds::resolve_domain(common.domain);
    o.type_information = common.type_information;
    o.round_deadline = std::chrono::milliseconds(deadline_ms);
    swarm::positioning_service::PositioningService service(s, o);
    stop.set([&service] { service.stop(); });
    const int rc = service.run();
    stop.clear();
    return rc;
  });
}
