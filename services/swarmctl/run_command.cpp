#include "run_command.hpp"

#include "exit_code.hpp"
#include "supervisor.hpp"

#include "child_process.hpp"
#include "flight_observer.hpp"
#include "flight_report.hpp"
#include "mission_observer.hpp"
#include "recorder.hpp"
#include "round_report.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/dds/event_loop.hpp"
#include "swarm/dds/participant.hpp"
#include "swarm/dds/shutdown.hpp"
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/state/state_file_io.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <google/protobuf/text_format.h>

#include <atomic>
#include <fstream>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <ostream>

namespace swarm::cli {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

int fresh_domain() { return 100 + static_cast<int>(::getpid() % 100); }

// Stop in reverse order (drones, formation, positioning) and reap everyone. The formation's own
// exit status is its verdict, not an unclean exit.
void stop_children(Supervisor& supervisor, std::ostream& err) {
  std::vector<std::string> unclean = supervisor.stop_all();
  std::erase_if(unclean, [](const std::string& u) { return u.rfind("swarm-formation", 0) == 0; });
  if (!unclean.empty()) err << fmt::format("swarmctl run: unclean exits: {}\n", fmt::join(unclean, ", "));
}

// The supervisor's verdict and the formation's exit, checked every tick of both run loops: an exit
// code when the mission cannot go on.
std::optional<int> check_services(Supervisor& supervisor, std::optional<std::size_t> formation, std::optional<Clock::time_point>& formation_exit,
                                  std::ostream& err) {
  supervisor.tick(Clock::now());
  if (supervisor.gave_up()) {
    err << fmt::format("swarmctl run: {} died and was not restarted again; stopping the mission\n", *supervisor.gave_up());
    return exit_service_failed;
  }
  if (!formation) return std::nullopt;
  const auto rc = supervisor.exited(*formation);
  if (rc && !formation_exit) formation_exit = Clock::now();
  // The formation ended without its final status reaching us: give the status a moment (a reader
  // new to a restarted writer may get it only at the writer's next heartbeat, 3 s), then stop. Its
  // exit code is its verdict: 1 failed, 2 setup; 0 without a converged status is a failure here.
  if (formation_exit && Clock::now() - *formation_exit > std::chrono::seconds(5)) {
    if (*rc == 0)
      err << fmt::format("swarmctl run: swarm-formation reports converged (exit 0), but no status of it reached this scorer within 5 s "
                         "(a lossy network, or a scorer discovered late): the mission is not scored (log {})\n",
                         supervisor.process(*formation).log_path());
    else
      err << fmt::format("swarmctl run: swarm-formation exited with {} (log {})\n", *rc, supervisor.process(*formation).log_path());
    return *rc == 0 || *rc == 1 ? exit_failed : *rc == 2 ? exit_usage : exit_service_failed;
  }
  return std::nullopt;
}

void report_recording(Recorder* recorder, std::ostream& err) {
  if (!recorder) return;
  try {
    recorder->close();
  } catch (const std::exception& e) {
    err << "swarmctl run: " << e.what() << "\n";
  }
  err << "swarmctl run: " << recording_report(*recorder) << "\n";
}

// A flying mission: wait for the formation to complete the plan, then score the true poses (the PID
// flight as flown) and, for comparison, the same flight without correction, simulated offline with
// the same seed (a flight cannot be flown twice).
int fly(const scenario::Scenario& s, const RunOptions& o, int domain, dds::EventLoop& loop, FlightObserver& observer,
        Supervisor& supervisor, std::optional<std::size_t> formation, const std::string& log_dir, std::ostream& out, std::ostream& err) {
  const std::size_t processes = supervisor.size();
  if (!o.json)
    out << fmt::format("scenario {}: flying over DDS domain {}, {} processes, time scale {} (logs in {})\n", s.mission().name(), domain, processes, o.time_scale,
                       log_dir)
        << std::flush;
  double plan_s = 0;
  for (const auto& leg : s.mission().flight_plan().leg()) plan_s += leg.duration_s();
  const int timeout_s = o.timeout_s.value_or(static_cast<int>(3.0 * plan_s / o.time_scale) + 60);
  const auto deadline = Clock::now() + std::chrono::seconds(timeout_s);
  std::optional<Clock::time_point> formation_exit;
  int rc = exit_timeout;
  while (true) {
    if (!loop.run_until(Clock::now() + std::chrono::milliseconds(20))) break;
    const auto phase = observer.last_phase();
    if (phase == msg::PHASE_COMPLETED || phase == msg::PHASE_FAILED) {
      rc = phase == msg::PHASE_COMPLETED ? exit_ok : exit_failed;
      // The last poses may still be on their way: a moment for them.
      loop.run_until(Clock::now() + std::chrono::milliseconds(300));
      break;
    }
    if (const auto failed = check_services(supervisor, formation, formation_exit, err)) {
      rc = *failed;
      break;
    }
    if (Clock::now() > deadline) {
      err << fmt::format("swarmctl run: timeout after {} s (logs in {})\n", timeout_s, log_dir);
      rc = exit_timeout;
      break;
    }
  }
  const sim::FlightResult pid = observer.result();
  const sim::FlightResult none = sim::run_flight_mission(s, {}, false);
  const int missing = observer.poses_missing();
  if (missing > 0)
    err << fmt::format("swarmctl run: {} true poses never reached this scorer (sim/ground_truth): the steps they belong to are scored over the "
                       "other drones, so these figures are not exactly the flight's\n",
                       missing);
  if (o.json) {
    for (const auto& row : flight_leg_rows(pid, none)) out << row.dump() << "\n";
    nlohmann::ordered_json summary = flight_summary(pid, none);
    summary["rounds"] = observer.rounds();
    summary["completed"] = rc == 0;
    summary["steps_scored"] = pid.samples.size();
    summary["poses_missing"] = missing;
    summary["lost"] = std::vector<int>(observer.lost().begin(), observer.lost().end());
    const std::set<int> back = observer.back();
    summary["back"] = std::vector<int>(back.begin(), back.end());
    summary["domain"] = domain;
    summary["restarts"] = supervisor.restarts();
    out << nlohmann::ordered_json{{"summary", summary}}.dump() << "\n";
  } else {
    print_flight_table(fmt::format("{} of {} steps flown and scored; {} rounds; no correction simulated offline (same seed)", pid.samples.size(),
                                   control::plan_steps(s.mission().flight_plan()),
                                   observer.rounds()),
                       pid, none, out);
    if (!observer.lost().empty()) out << fmt::format("lost: {}\n", fmt::join(observer.lost(), " "));
    if (const std::set<int> back = observer.back(); !back.empty()) out << fmt::format("lost and back: {}\n", fmt::join(back, " "));
  }
  return rc;
}

}  // namespace

std::string executable_dir() { return fs::read_symlink("/proc/self/exe").parent_path().string(); }

namespace {

// A file shipped under deploy/ (`dir`/`name`): next to the build tree, in an install's
// share/silentswarm/, or in the source tree; empty when none has it.
std::string shipped(const std::string& dir, const std::string& name) {
  const fs::path bin = executable_dir();
  for (const fs::path& candidate : {bin / "../../deploy" / dir / name, bin / "../share/silentswarm" / dir / name,
                                    fs::path(SWARM_SOURCE_DIR) / "deploy" / dir / name})
    if (fs::exists(candidate)) return fs::canonical(candidate).string();
  return {};
}

}  // namespace

std::string pki_script() { return shipped("security", "make-pki.sh"); }

namespace {
// The drones of each drone process swarmctl run starts: the formation's ids in order, `per` a process.
std::vector<std::vector<int>> drone_groups(const std::vector<int>& ids, int per) {
  std::vector<std::vector<int>> groups;
  for (std::size_t k = 0; k < ids.size(); k += static_cast<std::size_t>(per))
    groups.emplace_back(ids.begin() + static_cast<long>(k), ids.begin() + static_cast<long>(std::min(ids.size(), k + static_cast<std::size_t>(per))));
  return groups;
}
}  // namespace

std::string default_profile() { return shipped("fastdds", "loopback.xml"); }

int run_mission(const RunOptions& o, std::ostream& out, std::ostream& err) {
  scenario::Scenario s;
  if (const auto e = control::load_checked_scenario(o.scenario_path, s)) {
    err << "swarmctl run: " << e->what() << "\n";
    return exit_usage;
  }
  const bool flying = s.mission().has_flight_plan();
  const control::Formation formation = control::formation_from_spec(s.mission().formation());
  const int domain = o.domain.value_or(o.attach ? dds::resolve_domain(std::nullopt) : fresh_domain());
  std::string profile = o.profile;
  if (profile.empty()) {
    const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
    profile = env && *env ? env : default_profile();
  }
  if (profile.empty() || !fs::exists(profile)) {
    err << "swarmctl run: no Fast DDS profile found (looked for deploy/fastdds/loopback.xml); give --profile\n";
    return exit_usage;
  }
  const std::string bin = executable_dir();
  const std::string log_dir = o.attach ? std::string{} : o.log_dir.empty() ? (fs::temp_directory_path() / fmt::format("swarmctl-run-{}", ::getpid())).string() : o.log_dir;
  if (!o.attach) fs::create_directories(log_dir);
  std::map<std::string, std::string> env{{"SWARM_DOMAIN_ID", std::to_string(domain)}, {"FASTRTPS_DEFAULT_PROFILES_FILE", profile}};
  if (o.secure) {
    if (o.attach) {
      err << "swarmctl run: --secure makes a PKI for the processes it starts; attached, give the mission's --security-dir\n";
      return exit_usage;
    }
    // A throw-away PKI for this run: an identity per process it starts, as make-pki.sh names them.
    // One `--process A-B` per drone process, as they are started below (a formation's ids need not
    // start at 0: the cone's are 1..15).
    const std::string script = pki_script(), pki = log_dir + "/pki";
    std::string processes;
    for (const std::vector<int>& group : drone_groups(formation.ids(), std::max(1, o.drones_per_process))) {
      if (group.back() - group.front() + 1 != static_cast<int>(group.size())) {
        err << fmt::format("swarmctl run --secure: drones {} would share a process but their ids are not consecutive (make-pki.sh names a "
                           "drone process's identity by its range); use --drones-per-process 1\n",
                           fmt::join(group, ","));
        return exit_usage;
      }
      processes += group.size() == 1 ? fmt::format(" --process {}", group.front()) : fmt::format(" --process {}-{}", group.front(), group.back());
    }
    const std::string cmd = fmt::format("'{}' --dir '{}'{} > '{}/pki.log' 2>&1", script, pki, processes, log_dir);
    if (script.empty() || std::system(cmd.c_str()) != 0) {
      err << fmt::format("swarmctl run: could not make the run's PKI ({}; see {}/pki.log)\n", script.empty() ? "make-pki.sh not found" : cmd, log_dir);
      return exit_usage;
    }
    ::setenv("SWARM_SECURITY_DIR", pki.c_str(), 1);
  }
  if (const std::string pki = dds::security_dir(); !pki.empty()) env["SWARM_SECURITY_DIR"] = fs::absolute(pki).string();
  // This process's own participant (the scorer) uses the same profile.
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", profile.c_str(), 1);

  dds::EventLoop loop;
  MissionObserver observer(formation, std::chrono::milliseconds(1500), !(s.mission().noise().drift_m() > 0.0));
  std::atomic<bool> interrupted{false};
  dds::SignalWatcher watcher([&](int) {
    interrupted = true;
    loop.stop();
  });
  dds::ParticipantOptions po;
  po.domain = domain;
  po.name = o.attach ? "swarmctl run --attach" : "swarmctl run";
  po.user_data = "swarmctl";
  po.identity = "recorder";  // the scorer reads sim/ground_truth, and --record records everything
  po.type_information = o.type_information;
  auto participant = std::make_unique<dds::Participant>(po);
  FlightObserver flight_observer(s);
  participant->reader(dds::kFormationStatus, [&](const msg::FormationStatus& st, const auto&) {
    loop.post([&, st] {
      if (flying) flight_observer.on_status(st);
      else observer.on_status(st);
    });
  });
  participant->reader(dds::kGroundTruth, [&](const msg::GroundTruth& g, const auto&) {
    loop.post([&, g] {
      if (flying) flight_observer.on_truth(g);
      else observer.on_truth(g);
    });
  });
  std::unique_ptr<Recorder> recorder;
  if (!o.record.empty()) try {
      const std::string name = o.attach ? "swarmctl run --attach" : "swarmctl run";
      auto rpo = recorder_participant(domain, name + " recorder");
      rpo.type_information = o.type_information;
      recorder = std::make_unique<Recorder>(rpo, RecorderOptions{.path = o.record, .recorder_name = name, .scenario_path = o.scenario_path, .compression = o.record_compression});
    } catch (const std::exception& e) {
      err << "swarmctl run: " << e.what() << "\n";
      return exit_usage;
    }

  // The children: positioning and formation first, then the drones.
  Supervisor supervisor(o.restart, [&err](const std::string& line) { err << "swarmctl run: " << line << "\n" << std::flush; });
  // The services get the mission alone (a scenario without its simulation part), in a file of
  // their own; only the simulated drones (swarm-drone-sim) read the whole scenario.
  const std::string mission_path = o.attach ? std::string{} : log_dir + "/mission.textproto";
  if (!o.attach) {
    scenario::Scenario mission_only;
    *mission_only.mutable_mission() = s.mission();
    std::string text;
    google::protobuf::TextFormat::PrintToString(mission_only, &text);
    std::ofstream(mission_path) << "# " << o.scenario_path << "'s mission, without the simulation (what swarm-positioning and swarm-formation read)\n"
                                << text;
  }
  auto with = [&](std::vector<std::string> argv, const std::string& file) {
    argv.insert(argv.end(), {"--scenario", file, "--domain", std::to_string(domain)});
    if (o.type_information) argv.emplace_back("--type-information");
    return argv;
  };
  auto service = [&](std::vector<std::string> argv) { return with(std::move(argv), mission_path); };
  auto common = [&](std::vector<std::string> argv) { return with(std::move(argv), o.scenario_path); };
  std::optional<std::size_t> formation_process;
  // State files are for restarts within this run: one left in a reused --log-dir must not resume
  // an earlier mission.
  const std::string state_file = log_dir + "/formation-state.json";
  auto drone_state_file = [&](int first) { return fmt::format("{}/swarm-drone-{}-state.json", log_dir, first); };
  if (!o.attach) {
    state::remove(state_file);
    for (int id : formation.ids()) state::remove(drone_state_file(id));
  }
  if (!o.attach) try {
    supervisor.add({service({bin + "/swarm-positioning"}), env, log_dir + "/swarm-positioning.log"});
    // A restarted formation continues from its state file (round, beliefs, emissions, membership).
    formation_process = supervisor.add({service({bin + "/swarm-formation", "--round-period-ms", std::to_string(o.round_period_ms),
                                                 "--time-scale", fmt::format("{}", o.time_scale), "--state-file", state_file,
                                                 // this scorer must see the mission from its first round
                                                 "--await-peer", "swarmctl"}),
                                        env, log_dir + "/swarm-formation.log"});
    for (const std::vector<int>& group : drone_groups(formation.ids(), std::max(1, o.drones_per_process))) {
      // A restarted drone goes on from its state file (rounds, commands flown, the simulated body).
      std::vector<std::string> argv =
          common({bin + "/swarm-drone-sim", "--ids", fmt::format("{}", fmt::join(group, ",")), "--state-file", drone_state_file(group.front())});
      if (group.size() == 1 && std::count(o.anonymous.begin(), o.anonymous.end(), group[0])) argv.emplace_back("--anonymous");
      supervisor.add({argv, env, fmt::format("{}/swarm-drone-{}.log", log_dir, group.front())});
    }
  } catch (const std::exception& e) {
    err << "swarmctl run: " << e.what() << "\n";
    return exit_usage;
  }

  if (flying) {
    const int rc = fly(s, o, domain, loop, flight_observer, supervisor, formation_process, log_dir, out, err);
    stop_children(supervisor, err);
    participant.reset();
    report_recording(recorder.get(), err);
    if (interrupted) err << "swarmctl run: interrupted; stopping the mission\n";
    return interrupted ? exit_interrupted : rc;
  }
  if (!o.json) {
    if (o.attach)
      out << fmt::format("scenario {}: {} over DDS domain {}, attached (services run elsewhere)\n", s.mission().name(), formation.describe(), domain);
    else
      out << fmt::format("scenario {}: {} over DDS domain {}, {} processes (logs in {})\n", s.mission().name(), formation.describe(), domain,
                         supervisor.size(), log_dir);
    out << table_header() << std::flush;
  }
  // Keeping station, the watch takes its periods in real time (a period is the scenario's
  // round_duration_s unless --round-period-ms says otherwise): the default covers them, 1.5 times over.
  const double period_s = o.round_period_ms > 0 ? o.round_period_ms / 1000.0 : s.mission().kinematics().round_duration_s();
  const int watch = s.mission().stop().keep_station_rounds();
  const int timeout_s = o.timeout_s.value_or(watch > 0 ? 120 + static_cast<int>(1.5 * (watch + s.mission().stop().max_rounds()) * period_s) : 120);
  const auto deadline = Clock::now() + std::chrono::seconds(timeout_s);
  std::vector<sim::RoundRecord> rounds;
  std::optional<Clock::time_point> formation_exit;
  int rc = exit_timeout;
  while (true) {
    if (!loop.run_until(Clock::now() + std::chrono::milliseconds(20))) break;
    while (auto r = observer.next()) {
      out << (o.json ? round_json(*r).dump() + "\n" : table_row(*r)) << std::flush;
      rounds.push_back(*r);
    }
    const auto phase = observer.last_phase();
    if (phase == msg::PHASE_CONVERGED || phase == msg::PHASE_FAILED) {
      rc = phase == msg::PHASE_CONVERGED ? exit_ok : exit_failed;
      break;
    }
    if (const auto failed = check_services(supervisor, formation_process, formation_exit, err)) {
      rc = *failed;
      break;
    }
    if (Clock::now() > deadline) {
      err << fmt::format("swarmctl run: timeout after {} s{}\n", timeout_s, o.attach ? "" : fmt::format(" (logs in {})", log_dir));
      rc = exit_timeout;
      break;
    }
  }
  if (interrupted) {
    err << "swarmctl run: interrupted; stopping the mission\n";
    rc = exit_interrupted;
  }
  stop_children(supervisor, err);
  participant.reset();
  report_recording(recorder.get(), err);
  if (!observer.skipped().empty())
    err << fmt::format("swarmctl run: the status of round(s) {} never reached this scorer (a later one did; the topic keeps only the "
                       "latest): not scored\n",
                       fmt::join(observer.skipped(), ","));

  std::vector<int> lost;
  for (const auto& [id, state] : observer.last_states())
    if (state == msg::DRONE_LOST) lost.push_back(id);
  if (!rounds.empty()) {
    const sim::RoundRecord& last = rounds.back();
    const positioning::IntegrityParams integrity = control::integrity_params(s.mission());
    sim::IntegrityTally tally;
    for (const sim::RoundRecord& r : rounds) tally.add(r, integrity.alert_limit_m);
    if (o.json) {
      nlohmann::ordered_json summary;
      summary["converged"] = rc == 0;
      summary["rounds"] = last.round;
      summary["max_slot_error_m"] = last.score.max_slot_error_m;
      summary["rms_slot_error_m"] = last.score.rms_slot_error_m;
      summary["emissions_total"] = last.emissions_total;
      summary["lost"] = lost;
      summary["domain"] = domain;
      summary["processes"] = supervisor.size();
      summary["restarts"] = supervisor.restarts();
      summary["integrity"] = integrity_json(tally, integrity);
      out << nlohmann::ordered_json{{"summary", summary}}.dump() << "\n";
    } else {
      out << final_line(rc == 0, last.round, last.emissions_total, last.score);
      out << integrity_line(tally, integrity);
      if (!lost.empty()) out << fmt::format("lost: {}\n", fmt::join(lost, " "));
      for (const auto& [name, n] : supervisor.restarts_by_service()) out << fmt::format("restarted: {} x{}\n", name, n);
    }
  }
  return rc;
}

}  // namespace swarm::cli
