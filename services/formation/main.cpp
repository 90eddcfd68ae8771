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
  // One set of timeouts for both kinds of mission (control::MissionTiming); what only one kind uses
  // says so. A flight's round timeout defaults to its own (kFlightRoundTimeout) unless given.
  swarm::control::MissionTiming timing;
  auto ms = [](std::chrono::milliseconds& field) { return [&field](int v) { field = std::chrono::milliseconds(v); }; };
  std::string state_file;
  app.add_option("--scenario", scenario_path, "scenario file (formation, emitter policy, controller, stop criteria)")->required()->check(CLI::ExistingFile);
  app.add_option_function<int>("--start-timeout-ms", ms(timing.start_timeout), "start with the drones present by then (default 10000)")
      ->check(CLI::Range(0, 3600000));
  app.add_option_function<int>("--join-timeout-ms", ms(timing.join_timeout), "adjusting: give up on drones not seen by then (default 30000)")
      ->check(CLI::Range(0, 3600000));
  auto* round_timeout = app.add_option_function<int>("--round-timeout-ms", ms(timing.round_timeout),
                                                     "wait this long for a round's estimates (default 5000; flying 3000)")
                            ->check(CLI::Range(10, 3600000));
  app.add_option_function<int>("--round-period-ms", ms(timing.round_period), "adjusting: minimum time between rounds (default 0)")
      ->check(CLI::Range(0, 3600000));
  app.add_option_function<int>("--step-timeout-ms", ms(timing.step_timeout), "flying: wait this long for a step's IMU states (default 1000)")
      ->check(CLI::Range(10, 3600000));
  app.add_option("--state-file", state_file,
                 "adjusting: resume from this file if it exists, and keep it current (written atomically every round)");
  std::string await_peer;
  app.add_option("--await-peer", await_peer,
                 "adjusting: start only once a participant with this user data is discovered and a status reader matched, or at "
                 "the start timeout "
                 "(swarmctl run passes its scorer's, \"swarmctl\")");
  app.add_option("--time-scale", timing.time_scale, "flying: mission time runs this many times faster than real time")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1000.0));
  CLI11_PARSE(app, argc, argv);
  return swarm::dds::run_service("swarm-formation", common, [&](swarm::dds::StopHook& stop) {
    const swarm::scenario::Mission s = swarm::dds::load_mission_or_throw(scenario_path);
    if (s.has_flight_plan()) {
      swarm::formation_service::FlightOptions o;
      o.domain = swarm::dds::resolve_domain(common.domain);
      o.type_information = common.type_information;
      o.timing = timing;
      if (round_timeout->count() == 0) o.timing.round_timeout = swarm::control::kFlightRoundTimeout;
      swarm::formation_service::FlightService service(s, o);
      stop.set([&service] { service.stop(); });
      const int rc = service.run();
      stop.clear();
      return rc;
    }
    swarm::formation_service::FormationOptions o;
    o.domain = swarm::dds::resolve_domain(common.domain);
    o.type_information = common.type_information;
    o.timing = timing;
    // Keeping station, a silent period is time the drones drift in: without a pace of its own, one
    // period is the scenario's round duration (the time a round's move takes), in real time.
    if (timing.round_period.count() == 0 && s.stop().keep_station_rounds() > 0)
      o.timing.round_period = std::chrono::milliseconds(static_cast<long>(1000.0 * s.kinematics().round_duration_s()));
    o.state_file = state_file;
    o.await_peer = await_peer;
    swarm::formation_service::FormationService service(s, o);
    stop.set([&service] { service.stop(); });
    const int rc = service.run();
    stop.clear();
    return rc;
  });
}
