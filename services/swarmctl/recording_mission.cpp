#include "recording_mission.hpp"

#include "mission_observer.hpp"
#include "recording_convert.hpp"
#include "swarm/control/adjustment.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/recording/recording_file.hpp"
#include "swarm/scenario/scenario_file.hpp"

#include <fmt/format.h>

#include <set>
#include <stdexcept>

namespace swarm::cli {

RecordedMission recorded_mission(const std::string& path, const std::string& scenario_path) {
  recording::RecordingReader reader(path);
  if (reader.error()) throw RecordingError(*reader.error(), false);
  const recording::Header& h = reader.header();

  scenario::Scenario s;
  std::string scenario_name;
  if (!scenario_path.empty()) {
    if (const auto e = control::load_checked_scenario(scenario_path, s)) throw RecordingError(e->what(), false);
    scenario_name = scenario_path;
  } else if (!h.scenario_text().empty()) {
    if (const auto e = control::parse_checked_scenario(h.scenario_text(), path + " (its scenario " + h.scenario_name() + ")", s))
      throw RecordingError(e->what(), false);
    scenario_name = h.scenario_name();
  } else {
    throw RecordingError(fmt::format("{}: the recording holds no scenario (recorded by \"{}\"); give it with --scenario", path, h.recorder()), false);
  }

  RecordedMission out;
  sim::MissionResult& m = out.mission;
  m.scenario = s.mission().name().empty() ? scenario_name : s.mission().name();
  m.formation = control::formation_from_spec(s.mission().formation());
  const control::AdjustmentConfig config = control::adjustment_config(s.mission());
  m.policy = control::AdjustmentController(m.formation, config).policy_name();
  m.estimation = config.estimation == control::Estimation::cooperative ? "cooperative" : "individual";

  // Everything is in the file: no grace for poses still on their way.
  MissionObserver observer(m.formation, std::chrono::milliseconds(0));
  recording::Record r;
  std::int64_t first_ns = -1, last_ns = 0;
  bool converged = false;
  while (reader.next(r)) {
    if (first_ns < 0) first_ns = r.receive_ns();
    last_ns = r.receive_ns();
    if (r.has_formation_status()) {
      const msg::FormationStatus st = from_proto(r.formation_status());
      converged = converged || st.converged();
      observer.on_status(st);
    } else if (r.has_ground_truth()) {
      observer.on_truth(from_proto(r.ground_truth()));
    }
  }
  if (reader.error()) throw RecordingError(*reader.error(), true);
  if (reader.truncated()) out.warning = reader.summary();
  while (auto round = observer.next()) m.rounds.push_back(*round);
  if (m.rounds.size() < 2)
    throw RecordingError(fmt::format("{}: no completed round in the recording ({} records: a formation status and the poses of a round are needed)",
                                         path, reader.records()),
                         false);
  m.converged = converged;
  m.rounds_used = m.rounds.back().round;
  m.emissions_total = m.rounds.back().emissions_total;
  out.source = fmt::format("recording of DDS domain {} by {}, {:.1f} s, {} samples", h.domain(), h.recorder(),
                           first_ns < 0 ? 0.0 : static_cast<double>(last_ns - first_ns) * 1e-9, reader.records());
  return out;
}

}  // namespace swarm::cli
