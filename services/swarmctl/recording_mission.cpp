#include "recording_mission.hpp"

#include "mission_observer.hpp"
#include "recorded_topics.hpp"
#include "swarm/control/adjustment.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/scenario/scenario_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <set>
#include <stdexcept>

namespace swarm::cli {

RecordedMission recorded_mission(const std::string& path, const std::string& scenario_path, const RecordingRange& range) {
  OpenRecording file;
  try {
    RecordingRange r = range;
    r.topics = {};
    file = open_recording(path, r);
  } catch (const std::exception& e) {
    throw RecordingError(e.what(), false);
  }
  const auto& reader = file.reader;
  recording::Query& query = file.query;
  query.topics = {std::string(dds::kFormationStatus.name), std::string(dds::kGroundTruth.name)};
  std::string recorder = "an unknown recorder", domain = "?";
  std::vector<recording::mcap::Attachment> attachments;
  try {
    for (const auto& md : reader->metadata())
      if (md.name == "silentswarm") {
        if (const auto it = md.metadata.find("recorder"); it != md.metadata.end()) recorder = it->second;
        if (const auto it = md.metadata.find("domain"); it != md.metadata.end()) domain = it->second;
      }
    attachments = reader->attachments();
  } catch (const std::exception& e) {
    throw RecordingError(e.what(), true);
  }
  scenario::Scenario s;
  std::string scenario_name;
  if (!scenario_path.empty()) {
    if (const auto e = control::load_checked_scenario(scenario_path, s)) throw RecordingError(e->what(), false);
    scenario_name = scenario_path;
  } else {
    const auto it = std::find_if(attachments.begin(), attachments.end(), [](const auto& a) { return a.media_type == "text/x-protobuf-text"; });
    if (it == attachments.end())
      throw RecordingError(fmt::format("{}: the recording holds no scenario (recorded by \"{}\"); give it with --scenario", path, recorder), false);
    if (const auto e = control::parse_checked_scenario(it->data, path + " (its scenario " + it->name + ")", s)) throw RecordingError(e->what(), false);
    scenario_name = it->name;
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
  bool converged = false;
  long read = 0;
  try {
    reader->read(query, [&](const recording::Message& msg) {
      ++read;
      if (const auto st = decode(dds::kFormationStatus, msg)) {
        converged = converged || st->converged();
        observer.on_status(*st);
      } else if (const auto g = decode(dds::kGroundTruth, msg)) {
        observer.on_truth(*g);
      }
    });
  } catch (const std::exception& e) {
    throw RecordingError(e.what(), true);
  }
  if (!reader->damage().empty())
    throw RecordingError(fmt::format("{} at byte {}: {} (`swarmctl info --salvage` rewrites the file without it)", path, reader->damage()[0].offset,
                                     reader->damage()[0].what),
                         true);
  if (!reader->indexed()) out.warning = fmt::format("{} is not indexed ({}): its complete chunks were read", path, reader->scan_reason());
  while (auto round = observer.next()) m.rounds.push_back(*round);
  if (m.rounds.size() < 2)
    throw RecordingError(fmt::format("{}: no completed round in the recording ({} statuses and poses: a formation status and the poses of a round "
                                     "are needed)",
                                     path, read),
                         false);
  m.converged = converged;
  m.rounds_used = m.rounds.back().round;
  m.emissions_total = m.rounds.back().emissions_total;
  const auto& st = reader->statistics();
  out.source = fmt::format("recording of DDS domain {} by {}, {:.1f} s, {} samples", domain, recorder,
                           st.message_count ? static_cast<double>(st.message_end_time - st.message_start_time) * 1e-9 : 0.0, st.message_count);
  return out;
}

}  // namespace swarm::cli
