// swarmctl run: a scenario as DDS processes (a launch file), scored as it flies.
#include "command.hpp"
#include "recording_query.hpp"
#include "run_command.hpp"

#include "swarm/dds/service_main.hpp"

#include <iostream>
#include <memory>

namespace swarm::cli {

std::vector<Command> add_run(CLI::App& app) {
  struct Options {
    RunOptions run;
    std::string anonymous;
    std::string restart = "on-failure";
  };
  auto o = std::make_shared<Options>();
  RunOptions& run = o->run;
  auto* cmd = app.add_subcommand("run", "Run a scenario as DDS processes: drones, positioning, formation (a launch file)");
  cmd->add_option("scenario", run.scenario_path, "Scenario file (Protobuf text format)")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--json", run.json, "One JSON object per round, then a summary (the schema of simulate --json)");
  cmd->add_option("--domain", run.domain, "DDS domain (default: a fresh one from the pid; with --attach $SWARM_DOMAIN_ID)")->check(CLI::Range(0, 232));
  cmd->add_option("--profile", run.profile, "Fast DDS XML profile (default: $FASTRTPS_DEFAULT_PROFILES_FILE, else deploy/fastdds/loopback.xml)");
  cmd->add_option("--drones-per-process", run.drones_per_process, "Simulated drones hosted per swarm-drone-sim process")->check(CLI::Range(1, 1024));
  cmd->add_option("--round-period-ms", run.round_period_ms, "Minimum time between rounds")->check(CLI::Range(0, 600000));
  cmd->add_option("--time-scale", run.time_scale, "Flying: mission time runs this many times faster than real time (default 1)")
      ->check(finite_range(0.01, 1000.0));
  cmd->add_option("--timeout", run.timeout_s, "Give up after this many seconds")->check(CLI::Range(1, 86400));
  cmd->add_option("--log-dir", run.log_dir, "Where the services' logs go (default: a new folder under $TMPDIR)");
  cmd->add_option("--anonymous", o->anonymous, "Drones that announce their emissions without their number, e.g. 4,7");
  cmd->add_flag("--type-information", run.type_information, "Announce type objects in discovery (Fast DDS tools)");
  cmd->add_option("--restart", o->restart, "Restart a service that dies of a signal (crash, SIGKILL): on-failure or never")
      ->capture_default_str()
      ->check(CLI::IsMember({"on-failure", "never"}));
  cmd->add_option("--max-restarts", run.restart.max_restarts, "Restarts per service before the mission is given up (exit 4)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  cmd->add_option("--record", run.record, "Also record every topic to this MCAP file (see swarmctl record)");
  add_compression_option(*cmd, run.record_compression);
  auto* secure = cmd->add_flag("--secure", run.secure, "DDS Security with a throw-away PKI made for this run (deploy/security/make-pki.sh)");
  // --secure makes its own PKI and points every process at it: a --security-dir beside it would be ignored.
  dds::add_security_option(*cmd)->excludes(secure);
  cmd->add_flag("--attach", run.attach,
                "Start nothing: score a mission whose services run elsewhere (containers, hosts); domain default $SWARM_DOMAIN_ID");
  return {{cmd,
           [o] {
             if (!o->anonymous.empty()) o->run.anonymous = dds::parse_id_list(o->anonymous);
             o->run.restart.on_failure = o->restart == "on-failure";
             return run_mission(o->run, std::cout, std::cerr);
           },
           true}};
}

}  // namespace swarm::cli
