// swarm-formation: runs the rounds of a scenario's mission; see formation_service.hpp.
#include "flight_service.hpp"
#include "formation_service.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/service_main.hpp"

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"swarm-formation: schedules emitters, commands drones to their slots, reports the formation"};
  swarm::dds::CommonOptions common;
  swarm::dds::add_common_options(app, common);
  std::string scenario_path;
  int start_ms = 10000, join_ms = 30000, round_ms = 5000, period_ms = 0;
  double time_scale = 1.0;
  std::string state_file;
  app.add_option("--scenario", scenario_path, "scenario file (formation, emitter policy, controller, stop criteria)")->required()->check(CLI::ExistingFile);
  app.add_option("--start-timeout-ms", start_ms, "start with the drones present by then")->capture_default_str()->check(CLI::Range(0, 3600000));
  app.add_option("--join-timeout-ms", join_ms, "give up on drones not seen by then")->capture_default_str()->check(CLI::Range(0, 3600000));
  app.add_option("--round-timeout-ms", round_ms, "wait this long for a round's estimates")->capture_default_str()->check(CLI::Range(10, 3600000));
  app.add_option("--round-period-ms", period_ms, "minimum time between rounds")->capture_default_str()->check(CLI::Range(0, 3600000));
  app.add_option("--state-file", state_file,
                 "resume from this file if it exists, and keep it current (written atomically every round)");
  std::string await_peer;
  app.add_option("--await-peer", await_peer,
                 "adjusting: start only once a participant with this user data is discovered and a status reader matched, or at "
                 "the start timeout "
                 "(swarmctl run passes its scorer's, \"swarmctl\")");
  app.add_option("--time-scale", time_scale, "flying: mission time runs this many times faster than real time")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1000.0));
  CLI11_PARSE(app, argc, argv);
  return swarm::dds::run_service("swarm-formation", common, [&](swarm::dds::StopHook& stop) {
    const swarm::scenario::Scenario s = swarm::dds::load_mission_or_throw(scenario_path);
    if (s.has_flight_plan()) {
      swarm::formation_service::FlightOptions o;
      o.domain = swarm::dds::resolve_domain(common.domain);
      o.type_information = common.type_information;
      o.time_scale = time_scale;
      o.start_timeout = std::chrono::milliseconds(start_ms);
      o.round_timeout = std::chrono::milliseconds(std::min(round_ms, 3000));  // the default 5 s is for adjusting rounds
      swarm::formation_service::FlightService service(s, o);
      stop.set([&service] { service.stop(); });
      const int rc = service.run();
      stop.clear();
      return rc;
    }
    swarm::formation_service::FormationOptions o;
    o.domain = swarm::dds::resolve_domain(common.domain);
    o.type_information = common.type_information;
    o.start_timeout = std::chrono::milliseconds(start_ms);
    o.join_timeout = std::chrono::milliseconds(join_ms);
    o.round_timeout = std::chrono::milliseconds(round_ms);
    o.round_period = std::chrono::milliseconds(period_ms);
    // Keeping station, a silent period is time the drones drift in: without a pace of its own, one
    // period is the scenario's round duration (the time a round's move takes), in real time.
    if (period_ms == 0 && s.stop().keep_station_rounds() > 0)
      o.round_period = std::chrono::milliseconds(static_cast<long>(1000.0 * s.kinematics().round_duration_s()));
    o.state_file = state_file;
    o.await_peer = await_peer;
    swarm::formation_service::FormationService service(s, o);
    stop.set([&service] { service.stop(); });
    const int rc = service.run();
    stop.clear();
    return rc;
  });
}
