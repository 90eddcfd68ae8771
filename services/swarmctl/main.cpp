// swarmctl: the one command a SilentSwarm user types.
#include "analyze_command.hpp"
#include "bound_command.hpp"
#include "integrity_command.hpp"
#include "emissions_command.hpp"
#include "health_command.hpp"
#include "info_command.hpp"
#include "exit_code.hpp"
#include "locate_command.hpp"
#include "observe_command.hpp"
#include "plot_command.hpp"
#include "replay_command.hpp"
#include "run_command.hpp"
#include "simulate_command.hpp"
#include "tune_command.hpp"

#include "swarm/control/emitter_policy.hpp"
#include "swarm/dds/service_main.hpp"
#include "swarm/dds/shutdown.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace {

// CLI::Range lets NaN through (every comparison with it is false): `--sigma-deg nan` ran as σ = 0.
CLI::Validator finite_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](const std::string& text) -> std::string {
        double v = 0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return "not a number: " + text;
        } catch (const std::exception&) {
          return "not a number: " + text;
        }
        if (!std::isfinite(v) || v < lo || v > hi) return fmt::format("{} is not a finite number in [{}, {}]", text, lo, hi);
        return {};
      },
      fmt::format("FINITE in [{} - {}]", lo, hi));
}

int run_locate(const std::string& input) {
  swarm::cli::LocateCommand command;
  std::ifstream file;
  if (!input.empty() && input != "-") {
    std::error_code ec;
    if (std::filesystem::is_directory(input, ec)) {
      spdlog::error("input '{}' is a directory, not a file of JSON lines", input);
      return swarm::cli::exit_usage;
    }
    file.open(input);
    if (!file) {
      spdlog::error("cannot open input file '{}'", input);
      return swarm::cli::exit_usage;
    }
  }
  std::ios::sync_with_stdio(false);
  const auto& counters = command.run(file.is_open() ? static_cast<std::istream&>(file) : std::cin, std::cout);
  std::string codes;
  for (const auto& [code, n] : counters.by_code) codes += fmt::format("{}{} {}", codes.empty() ? "" : ", ", code, n);
  spdlog::info("locate: {} line(s), {} fix(es), {} error(s){}", counters.lines, counters.fixes, counters.errors,
               codes.empty() ? "" : " (" + codes + ")");
  // Every line was answered; the exit status still tells a script whether any of them failed.
  return counters.errors == 0 ? swarm::cli::exit_ok : swarm::cli::exit_failed;
}

}  // namespace

int main(int argc, char** argv) {
  // Logs go to stderr so stdout stays machine-readable.
  spdlog::set_default_logger(spdlog::stderr_color_mt("swarmctl"));
  spdlog::set_pattern("%^[%l]%$ %v");

  CLI::App app{"swarmctl: bearing-only positioning and formation control for silent UAV swarms"};
  app.require_subcommand(1);

  std::string input;
  auto* locate = app.add_subcommand("locate", "Locate receivers from pair angles or bearings (JSON lines in, JSON lines out)");
  locate->add_option("--input,-i", input, "Input file of JSON lines (default: stdin)");

  swarm::cli::SimulateOptions sim;
  auto* simulate = app.add_subcommand("simulate", "Run a scenario offline (the simulator holds the truth)");
  simulate->add_option("scenario", sim.scenario_path, "Scenario file (Protobuf text format)")->required();
  simulate->add_flag("--json", sim.json, "One JSON object per round, then a summary");
  simulate->add_option("--plot", sim.plot_path, "Write an SVG of trajectories and error per round");
  simulate->add_option("--runs", sim.runs, "Monte Carlo: this many seeded runs (seeds S, S+1, ...)")->check(CLI::Range(1, 100000));
  std::uint64_t seed = 0;
  double sigma_deg = 0;
  std::string estimation, policy;
  auto* seed_opt = simulate->add_option("--seed", seed, "Random seed (default: the scenario's)");
  auto* sigma_opt = simulate->add_option("--sigma-deg", sigma_deg, "Override the bearing noise σ (degrees)")->check(finite_range(0.0, 10.0));
  double outlier_fraction = 0, outlier_deg = 0;
  auto* outlier_fraction_opt = simulate->add_option("--outlier-fraction", outlier_fraction, "Override the sensor's gross-error rate (noise.outlier_fraction)")->check(finite_range(0.0, 0.5));
  auto* outlier_deg_opt = simulate->add_option("--outlier-deg", outlier_deg, "Override the gross errors' size, uniform in ± this (noise.outlier_deg)")->check(finite_range(0.0, 90.0));
  simulate->add_option("--estimation", estimation, "cooperative | individual")->check(CLI::IsMember({"cooperative", "individual"}));
  std::vector<std::string> policies;
  for (const auto& p : swarm::control::emitter_policies()) policies.emplace_back(p.name);
  simulate->add_option("--policy", policy, "Override the emitter policy: " + swarm::control::emitter_policy_names())->check(CLI::IsMember(policies));

  swarm::cli::TuneOptions tune;
  auto* tune_cmd = app.add_subcommand("tune", "Tune a flying scenario's PID gains and position filter over seeds (coordinate descent)");
  tune_cmd->add_option("scenarios", tune.scenario_paths, "Flying scenario files (one set of gains for all)")->required();
  tune_cmd->add_option("--seeds", tune.seeds, "Seeds to evaluate every candidate on")->capture_default_str()->check(CLI::Range(1, 10000));
  tune_cmd->add_option("--seed", tune.first_seed, "First seed")->capture_default_str();
  tune_cmd->add_option("--passes", tune.passes, "Passes over the parameters")->capture_default_str()->check(CLI::Range(1, 100));
  tune_cmd->add_option("--threads", tune.threads, "Threads (seeds are split between them)")->capture_default_str()->check(CLI::Range(1, 64));

  swarm::cli::AnalyzeOptions analyze;
  auto* analyze_cmd = app.add_subcommand("analyze", "Analyses backed by exhaustive evidence");
  analyze_cmd->require_subcommand(1);
  auto* unknown = analyze_cmd->add_subcommand("unknown-emitters", "Contest task 2: how many anonymous emitters identify every receiver?");
  unknown->add_option("--extra", analyze.extra, "Numbers of anonymous emitters to try, e.g. 1,2,3")->delimiter(',')->check(CLI::Range(1, 7));
  unknown->add_option("--deviation-m", analyze.deviation_m, "Receivers this far off their slots (seeded directions)")->check(finite_range(0.0, 30.0));
  unknown->add_option("--sigma-deg", analyze.sigma_deg, "Angle noise σ in degrees")->check(finite_range(0.0, 5.0));
  unknown->add_flag("--bearings", analyze.bearings, "Measure body-frame bearings instead of pair angles");
  unknown->add_flag("--json", analyze.json, "One JSON object");
  unknown->add_option("--seed", analyze.seed, "Random seed for deviations and noise");

  swarm::cli::BoundOptions bound;
  auto* bound_cmd = analyze_cmd->add_subcommand("bound", "The multi-round Cramér-Rao bound of every drone's final position, for a mission as flown");
  bound_cmd->add_option("scenario", bound.scenario_path, "Scenario file (Protobuf text format)")->required();
  std::uint64_t bound_seed = 0;
  double bound_sigma = 0;
  int bound_rounds = 0;
  auto* bound_seed_opt = bound_cmd->add_option("--seed", bound_seed, "Random seed (default: the scenario's)");
  auto* bound_sigma_opt = bound_cmd->add_option("--sigma-deg", bound_sigma, "Override the bearing noise σ (degrees)")->check(finite_range(0.0, 10.0));
  auto* bound_rounds_opt = bound_cmd->add_option("--rounds", bound_rounds, "Rounds to fly (default: the scenario's max_rounds)")->check(CLI::Range(1, 10000));
  bound_cmd->add_flag("--json", bound.json, "One JSON object per drone, then a summary");

  swarm::cli::IntegrityOptions integrity;
  auto* integrity_cmd = analyze_cmd->add_subcommand("integrity", "Every estimate of seeded runs against the truth: the Stanford diagram, availability, misleading rate");
  integrity_cmd->add_option("scenario", integrity.scenario_path, "Scenario file (Protobuf text format)")->required();
  integrity_cmd->add_option("--runs", integrity.runs, "Seeded runs (seeds S, S+1, ...)")->capture_default_str()->check(CLI::Range(1, 100000));
  std::uint64_t integrity_seed = 0;
  double integrity_fraction = 0, integrity_deg = 0;
  auto* integrity_seed_opt = integrity_cmd->add_option("--seed", integrity_seed, "First seed (default: the scenario's)");
  auto* integrity_fraction_opt = integrity_cmd->add_option("--outlier-fraction", integrity_fraction, "Override noise.outlier_fraction")->check(finite_range(0.0, 0.5));
  auto* integrity_deg_opt = integrity_cmd->add_option("--outlier-deg", integrity_deg, "Override noise.outlier_deg")->check(finite_range(0.0, 90.0));
  integrity_cmd->add_option("--plot", integrity.plot_path, "Write the Stanford diagram as SVG");
  integrity_cmd->add_flag("--json", integrity.json, "One JSON object");

  swarm::cli::EmissionsOptions emissions;
  auto* emissions_cmd = analyze_cmd->add_subcommand("emissions", "Accuracy against emissions: emission-control targets, seeded runs each");
  emissions_cmd->add_option("scenario", emissions.scenario_path, "Scenario file (Protobuf text format)")->required();
  emissions_cmd->add_option("--targets", emissions.targets, "quiet_below_m values to try (m; 0 = off)")
      ->delimiter(',')
      ->check(finite_range(0.0, 1000.0))
      ->capture_default_str();
  emissions_cmd->add_option("--runs", emissions.runs, "Seeded runs per target")->check(CLI::Range(1, 100000))->capture_default_str();
  std::uint64_t emissions_seed = 0;
  double emissions_sigma = 0;
  int emissions_rounds = 0;
  auto* emissions_seed_opt = emissions_cmd->add_option("--seed", emissions_seed, "First seed (default: the scenario's)");
  auto* emissions_sigma_opt =
      emissions_cmd->add_option("--sigma-deg", emissions_sigma, "Override the bearing noise σ (degrees)")->check(finite_range(0.0, 10.0));
  auto* emissions_rounds_opt =
      emissions_cmd->add_option("--rounds", emissions_rounds, "At most this many rounds (default: the scenario's max_rounds)")->check(CLI::Range(1, 10000));
  emissions_cmd->add_flag("--json", emissions.json, "One JSON object per target");

  swarm::cli::RunOptions run;
  std::string anonymous;
  auto* run_cmd = app.add_subcommand("run", "Run a scenario as DDS processes: drones, positioning, formation (a launch file)");
  run_cmd->add_option("scenario", run.scenario_path, "Scenario file (Protobuf text format)")->required()->check(CLI::ExistingFile);
  run_cmd->add_flag("--json", run.json, "One JSON object per round, then a summary (the schema of simulate --json)");
  run_cmd->add_option("--domain", run.domain, "DDS domain (default: a fresh one from the pid; with --attach $SWARM_DOMAIN_ID)")->check(CLI::Range(0, 232));
  run_cmd->add_option("--profile", run.profile, "Fast DDS XML profile (default: $FASTRTPS_DEFAULT_PROFILES_FILE, else deploy/fastdds/loopback.xml)");
  run_cmd->add_option("--drones-per-process", run.drones_per_process, "Simulated drones hosted per swarm-drone process")->check(CLI::Range(1, 1024));
  run_cmd->add_option("--round-period-ms", run.round_period_ms, "Minimum time between rounds")->check(CLI::Range(0, 600000));
  run_cmd->add_option("--time-scale", run.time_scale, "Flying: mission time runs this many times faster than real time (default 1)")
      ->check(finite_range(0.01, 1000.0));
  run_cmd->add_option("--timeout", run.timeout_s, "Give up after this many seconds")->check(CLI::Range(1, 86400));
  run_cmd->add_option("--log-dir", run.log_dir, "Where the services' logs go (default: a new folder under $TMPDIR)");
  run_cmd->add_option("--anonymous", anonymous, "Drones that announce their emissions without their number, e.g. 4,7");
  run_cmd->add_flag("--type-information", run.type_information, "Announce type objects in discovery (Fast DDS tools)");
  std::string restart_mode = "on-failure";
  run_cmd->add_option("--restart", restart_mode, "Restart a service that dies of a signal (crash, SIGKILL): on-failure or never")
      ->capture_default_str()
      ->check(CLI::IsMember({"on-failure", "never"}));
  run_cmd->add_option("--max-restarts", run.restart.max_restarts, "Restarts per service before the mission is given up (exit 4)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  run_cmd->add_option("--record", run.record, "Also record every topic to this .swarmrec file (see swarmctl record)");
  auto* secure_flag = run_cmd->add_flag("--secure", run.secure, "DDS Security with a throw-away PKI made for this run (deploy/security/make-pki.sh)");
  // --secure makes its own PKI and points every process at it: a --security-dir beside it was ignored.
  swarm::dds::add_security_option(*run_cmd)->excludes(secure_flag);
  run_cmd->add_flag("--attach", run.attach,
                    "Start nothing: score a mission whose services run elsewhere (containers, hosts); domain default $SWARM_DOMAIN_ID");

  swarm::cli::ObserveOptions observe;
  auto* status_cmd = app.add_subcommand("status", "Print the latest formation status of a running mission");
  status_cmd->add_option("--domain", observe.domain, "DDS domain (default: $SWARM_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  status_cmd->add_flag("--json", observe.json, "As one JSON object");
  status_cmd->add_option("--wait", observe.wait_s, "Seconds to wait for a status")->check(finite_range(0.1, 3600.0));
  status_cmd->add_option("--profile", observe.profile, "Fast DDS XML profile");
  swarm::dds::add_security_option(*status_cmd);
  std::string topic;
  auto* echo_cmd = app.add_subcommand("echo", "Print a topic's samples as JSON lines");
  echo_cmd->add_option("topic", topic, "e.g. swarm/position_estimates")->required();
  echo_cmd->add_option("--domain", observe.domain, "DDS domain (default: $SWARM_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  echo_cmd->add_option("--count", observe.count, "Stop after this many samples")->check(CLI::Range(1L, 1000000000L));
  echo_cmd->add_option("--timeout", observe.wait_s, "Stop after this many seconds (0: until Ctrl-C)")->check(finite_range(0.0, 86400.0));
  echo_cmd->add_option("--profile", observe.profile, "Fast DDS XML profile");
  swarm::dds::add_security_option(*echo_cmd);

  std::string record_output;
  auto* record_cmd = app.add_subcommand("record", "Record every topic of a mission to a .swarmrec file (length-delimited Protobuf)");
  record_cmd->add_option("-o,--output", record_output, "The recording to write (created or replaced)")->required();
  record_cmd->add_option("--domain", observe.domain, "DDS domain (default: $SWARM_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  record_cmd->add_option("--duration", observe.wait_s, "Stop after this many seconds (default: until Ctrl-C)")->check(finite_range(0.0, 864000.0));
  record_cmd->add_option("--profile", observe.profile, "Fast DDS XML profile");
  swarm::dds::add_security_option(*record_cmd);
  std::string record_scenario;
  record_cmd->add_option("--scenario", record_scenario, "The mission's scenario file, kept in the recording for `swarmctl plot`")
      ->check(CLI::ExistingFile);

  swarm::cli::ReplayOptions replay;
  std::string replay_topics;
  auto* replay_cmd = app.add_subcommand("replay", "Republish a .swarmrec recording on a domain");
  replay_cmd->add_option("recording", replay.path, "The .swarmrec file")->required();
  replay_cmd->add_option("--domain", replay.domain, "DDS domain (default: $SWARM_DOMAIN_ID, else 0)")->check(CLI::Range(0, 232));
  auto* speed = replay_cmd->add_option("--speed", replay.speed, "Pace relative to the recording (2 = twice as fast)")->check(finite_range(1e-3, 1e6));
  replay_cmd->add_flag("--as-fast-as-possible", replay.as_fast_as_possible, "No pacing: publish every sample at once")->excludes(speed);
  replay_cmd->add_option("--topics", replay_topics, "Only these topics, e.g. swarm/emitter_schedule,swarm/bearing_measurement");
  replay_cmd->add_option("--wait-subscribers", replay.wait_subscribers_s, "Seconds to wait for readers before the first sample")
      ->check(finite_range(0.0, 600.0));
  replay_cmd->add_option("--delay", replay.delay_s, "Seconds between the readers matching and the first sample")->check(finite_range(0.0, 600.0));
  replay_cmd->add_option("--reorder-window", replay.reorder_window_s, "Seconds a sample may have reached the recorder late and still be replayed when it was produced")
      ->check(finite_range(0.0, 3600.0));
  replay_cmd->add_option("--profile", replay.profile, "Fast DDS XML profile");

  std::string info_path;
  bool info_samples = false, info_json = false, info_salvage = false;
  auto* info_cmd = app.add_subcommand("info", "What a .swarmrec recording holds (or --samples: every record as a JSON line)");
  info_cmd->add_option("recording", info_path, "The .swarmrec file")->required();
  info_cmd->add_flag("--samples", info_samples, "Every record as a JSON line: receive_ns, topic, sample");
  info_cmd->add_flag("--json", info_json, "The summary as one JSON object");
  info_cmd->add_flag("--salvage", info_salvage, "Skip a damaged record to the next one whose length and checksum are right");

  swarm::cli::PlotOptions plot;
  auto* plot_cmd = app.add_subcommand("plot", "Draw a recorded mission as SVG: trajectories, error per round, emitters, snapshots");
  plot_cmd->add_option("recording", plot.input, "The .swarmrec file")->required();
  plot_cmd->add_option("-o,--output", plot.output, "The SVG to write")->required();
  plot_cmd->add_option("--scenario", plot.scenario, "The mission's scenario (default: the one stored in the recording)")->check(CLI::ExistingFile);

  std::string health_file = std::getenv("SWARM_HEALTH_FILE") ? std::getenv("SWARM_HEALTH_FILE") : "";
  double health_max_age_s = 5;
  auto* health_cmd = app.add_subcommand("health", "Container health check: is a service's health file fresh?");
  health_cmd->add_option("file", health_file, "The service's health file (default: $SWARM_HEALTH_FILE)");
  health_cmd->add_option("--max-age", health_max_age_s, "Seconds since the last beat that still count as healthy")->check(finite_range(0.1, 3600.0));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with code 0; every real usage error exits exit_usage.
    const int printed = app.exit(e);
    return printed == 0 ? swarm::cli::exit_ok : swarm::cli::exit_usage;
  }
  if (*health_cmd) {
    if (health_file.empty()) {
      std::cerr << "swarmctl health: give FILE or set SWARM_HEALTH_FILE\n";
      return 2;
    }
    return swarm::cli::run_health(health_file, health_max_age_s, std::cout, std::cerr);
  }
  if (*run_cmd || *status_cmd || *echo_cmd || *record_cmd || *replay_cmd) {
    // Before any DDS thread exists: SIGINT/SIGTERM go to a watcher that stops cleanly.
    swarm::dds::block_shutdown_signals();
    try {
      if (*run_cmd) {
        if (!anonymous.empty()) run.anonymous = swarm::dds::parse_id_list(anonymous);
        run.restart.on_failure = restart_mode == "on-failure";
        return swarm::cli::run_mission(run, std::cout, std::cerr);
      }
      if (*status_cmd) return swarm::cli::run_status(observe, std::cout, std::cerr);
      if (*replay_cmd) {
        std::stringstream list(replay_topics);
        for (std::string t; std::getline(list, t, ',');)
          if (!t.empty()) replay.topics.push_back(t);
        return swarm::cli::run_replay(replay, std::cout, std::cerr);
      }
      if (*record_cmd) {
        if (record_cmd->get_option("--duration")->count() == 0) observe.wait_s = 0;
        return swarm::cli::run_record(record_output, record_scenario, observe, std::cout, std::cerr);
      }
      if (echo_cmd->get_option("--timeout")->count() == 0) observe.wait_s = 0;
      return swarm::cli::run_echo(topic, observe, std::cout, std::cerr);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
  }
  if (*plot_cmd) return swarm::cli::run_plot(plot, std::cout, std::cerr);
  if (*info_cmd) return swarm::cli::run_info(info_path, info_samples, info_json, info_salvage, std::cout, std::cerr);
  if (*tune_cmd) return swarm::cli::run_tune(tune, std::cout, std::cerr);
  if (*unknown) return swarm::cli::run_analyze_unknown_emitters(analyze, std::cout);
  if (*emissions_cmd) {
    if (*emissions_seed_opt) emissions.overrides.seed = emissions_seed;
    if (*emissions_sigma_opt) emissions.overrides.sigma_deg = emissions_sigma;
    if (*emissions_rounds_opt) emissions.overrides.max_rounds = emissions_rounds;
    return swarm::cli::run_analyze_emissions(emissions, std::cout, std::cerr);
  }
  if (*integrity_cmd) {
    if (*integrity_seed_opt) integrity.overrides.seed = integrity_seed;
    if (*integrity_fraction_opt) integrity.overrides.outlier_fraction = integrity_fraction;
    if (*integrity_deg_opt) integrity.overrides.outlier_deg = integrity_deg;
    return swarm::cli::run_analyze_integrity(integrity, std::cout, std::cerr);
  }
  if (*bound_cmd) {
    if (*bound_seed_opt) bound.overrides.seed = bound_seed;
    if (*bound_sigma_opt) bound.overrides.sigma_deg = bound_sigma;
    if (*bound_rounds_opt) bound.overrides.max_rounds = bound_rounds;
    return swarm::cli::run_analyze_bound(bound, std::cout, std::cerr);
  }
  if (*locate) return run_locate(input);
  if (*simulate) {
    if (*seed_opt) sim.overrides.seed = seed;
    if (*sigma_opt) sim.overrides.sigma_deg = sigma_deg;
    if (*outlier_fraction_opt) sim.overrides.outlier_fraction = outlier_fraction;
    if (*outlier_deg_opt) sim.overrides.outlier_deg = outlier_deg;
    if (!estimation.empty()) sim.overrides.individual = estimation == "individual";
    if (!policy.empty()) sim.overrides.policy = policy;
    return swarm::cli::run_simulate(sim, std::cout, std::cerr);
  }
  return 0;
}
