// swarmctl info / plot / echo --from on recordings, in-process: a recording made from an offline
// mission plots the same rounds and scores `swarmctl simulate` reports, and the npm MCAP tools read
// it as we do; cut, damaged and foreign files give a clear error (with the byte offset where there
// is one) and the documented exit code, never a crash; a cut file is salvaged into an indexed one.
#include "emissions_report.hpp"
#include "info_command.hpp"
#include "mcap_tools.hpp"
#include "observe_command.hpp"
#include "plot_command.hpp"
#include "recording_file.hpp"
#include "recording_mission.hpp"
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/sim/mission.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace swarm::cli {
namespace {

namespace fs = std::filesystem;
const std::string kScenario = std::string(SWARM_SOURCE_DIR) + "/scenarios/cumcm-q1-3.textproto";
constexpr std::uint64_t kT0 = 1'800'000'000'000'000'000;

class RecordingCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("swarm-recording-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    scenario::Scenario s;
    ASSERT_FALSE(scenario::load_scenario(kScenario, s));
    offline_ = sim::run_adjustment_mission(s);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // What a recorder would have heard of the offline mission: each round's status, then every
  // drone's pose after it (emitting = false), 1 ms apart, with the scenario attached when
  // `with_scenario`; in chunks of 2 kB (several per file). `live`: written to `file`.live, and
  // `file` is a copy of it before the writer closed it (a recorder killed with -9).
  void write_recording(const std::string& file, bool with_scenario, bool killed = false,
                       recording::Compression compression = recording::Compression::zstd) const {
    RecordingFile f(killed ? file + ".live" : file, {7, "recording_cli_test", with_scenario ? kScenario : ""},
                    recording::WriterOptions{.compression = compression, .chunk_bytes = 2048});
    std::uint64_t t = kT0;
    for (const sim::RoundRecord& r : offline_.rounds) {
      if (r.round > 0) {
        msg::FormationStatus st;
        st.round(static_cast<std::uint32_t>(r.round));
        for (int e : r.emitters) st.emitters().push_back(e);
        for (const auto& [id, p] : r.positions) {
          msg::DroneStatus d;
          d.drone(id);
          d.state(msg::DRONE_OK);
          st.drones().push_back(d);
        }
        st.max_estimated_error_m(r.max_estimated_error_m);
        st.emissions_total(static_cast<std::uint32_t>(r.emissions_total));
        const bool last = &r == &offline_.rounds.back();
        st.converged(last && offline_.converged);
        st.phase(last && offline_.converged ? msg::PHASE_CONVERGED : msg::PHASE_ADJUSTING);
        t += 1'000'000;
        f.write(dds::kFormationStatus, st, t, t - 1000);
      }
      for (const auto& [id, p] : r.positions) {
        msg::GroundTruth g;
        g.drone(id);
        g.round(static_cast<std::uint32_t>(r.round));
        g.x(p.x());
        g.y(p.y());
        t += 1'000'000;
        f.write(dds::kGroundTruth, g, t, t - 1000);
      }
    }
    if (killed) {
      f.writer().flush();
      fs::copy_file(file + ".live", file);
      // ... and the chunk it was writing, half of it.
      std::string torn;
      recording::mcap::Encoder(torn).chunk({t, t, 300, 0, ""}, std::string(300, '\x05'));
      std::ofstream(file, std::ios::binary | std::ios::app) << torn.substr(0, 150);
    }
  }

  InfoOptions info(const std::string& file, bool samples = false, bool json = false) const {
    InfoOptions o;
    o.path = file;
    o.samples = samples;
    o.json = json;
    return o;
  }

  fs::path dir_;
  sim::MissionResult offline_;
};

TEST_F(RecordingCli, ARecordedMissionPlotsTheRoundsAndScoresOfSimulate) {
  write_recording(path("m.mcap"), true);
  test::expect_tools_accept(path("m.mcap"));
  const RecordedMission rec = recorded_mission(path("m.mcap"));
  ASSERT_EQ(rec.mission.rounds.size(), offline_.rounds.size());
  for (std::size_t k = 0; k < offline_.rounds.size(); ++k) {
    EXPECT_EQ(rec.mission.rounds[k].emitters, offline_.rounds[k].emitters) << "round " << k;
    EXPECT_NEAR(rec.mission.rounds[k].score.max_slot_error_m, offline_.rounds[k].score.max_slot_error_m, 1e-12) << "round " << k;
    EXPECT_NEAR(rec.mission.rounds[k].score.rms_slot_error_m, offline_.rounds[k].score.rms_slot_error_m, 1e-12) << "round " << k;
    EXPECT_EQ(rec.mission.rounds[k].max_estimated_error_m, offline_.rounds[k].max_estimated_error_m) << "round " << k;
  }
  EXPECT_TRUE(rec.mission.converged);
  EXPECT_EQ(rec.mission.policy, offline_.policy);
  EXPECT_EQ(rec.mission.formation.describe(), offline_.formation.describe());
  EXPECT_TRUE(rec.warning.empty());
  EXPECT_NE(rec.source.find("domain 7 by recording_cli_test"), std::string::npos) << rec.source;

  std::stringstream out, err;
  ASSERT_EQ(run_plot({path("m.mcap"), path("m.svg"), ""}, out, err), 0) << err.str();
  std::ifstream svg(path("m.svg"));
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("<svg ", 0), 0u);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
  EXPECT_NE(text.find("round 2"), std::string::npos) << "a snapshot per round";
}

TEST_F(RecordingCli, EveryCompressionReadsBackTheSameAndTheToolsAcceptIt) {
  using recording::Compression;
  std::string zstd_samples;
  for (const auto c : {Compression::zstd, Compression::lz4, Compression::none}) {
    const std::string file = path(std::string("c-") + (c == Compression::none ? "none" : std::string(recording::compression_name(c))) + ".mcap");
    write_recording(file, true, false, c);
    test::expect_tools_accept(file);
    const recording::McapReader r(file);
    for (const auto& chunk : r.chunk_indexes()) EXPECT_EQ(chunk.compression, c == Compression::none ? "" : std::string(recording::compression_name(c)));
    std::stringstream out, err;
    ASSERT_EQ(run_info(info(file, true), out, err), 0) << err.str();
    if (c == Compression::zstd) zstd_samples = out.str();
    else EXPECT_EQ(out.str(), zstd_samples) << "the same messages, whatever the compression";
  }
}

TEST_F(RecordingCli, ARecordingWithoutItsScenarioAsksForOne) {
  write_recording(path("m.mcap"), false);
  std::stringstream out, err;
  EXPECT_EQ(run_plot({path("m.mcap"), path("m.svg"), ""}, out, err), 2);
  EXPECT_NE(err.str().find("--scenario"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(path("m.svg")));
  std::stringstream out2, err2;
  EXPECT_EQ(run_plot({path("m.mcap"), path("m.svg"), kScenario}, out2, err2), 0) << err2.str();
}

TEST_F(RecordingCli, AKilledRecordersFileIsReadToItsLastChunkWithAWarningAndSalvaged) {
  write_recording(path("m.mcap"), true, /*killed=*/true);
  write_recording(path("whole.mcap"), true);
  test::expect_stream_readable(path("m.mcap"), 10);
  std::stringstream out, err;
  EXPECT_EQ(run_plot({path("m.mcap"), path("m.svg"), ""}, out, err), 0) << err.str();
  EXPECT_NE(err.str().find("not indexed"), std::string::npos) << err.str();
  std::stringstream iout, ierr;
  EXPECT_EQ(run_info(info(path("m.mcap"), false, true), iout, ierr), 0);
  EXPECT_NE(ierr.str().find("--salvage"), std::string::npos) << ierr.str();
  const auto j = nlohmann::json::parse(iout.str());
  EXPECT_FALSE(j["indexed"].get<bool>());
  EXPECT_FALSE(j["cut_at"].is_null());
  const auto whole = recording::McapReader(path("whole.mcap")).statistics().message_count;
  EXPECT_EQ(j["messages"].get<std::uint64_t>(), whole) << "every message was in a completed chunk";

  InfoOptions salvage = info(path("m.mcap"));
  salvage.salvage = true;
  std::stringstream sout, serr;
  ASSERT_EQ(run_info(salvage, sout, serr), 0) << serr.str();
  EXPECT_NE(sout.str().find("salvaged " + std::to_string(whole) + " messages"), std::string::npos) << sout.str();
  EXPECT_TRUE(recording::McapReader(path("m.mcap")).indexed());
  test::expect_tools_accept(path("m.mcap"));
}

TEST_F(RecordingCli, ADamagedChunkNamesTheByteAndExitsOne) {
  write_recording(path("m.mcap"), true);
  const auto chunk = recording::McapReader(path("m.mcap")).chunk_indexes().at(1).chunk_start_offset;
  {
    std::fstream f(path("m.mcap"), std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(static_cast<std::streamoff>(chunk + 100));
    f.put('\x33');
  }
  std::stringstream out, err;
  EXPECT_EQ(run_info(info(path("m.mcap"), true), out, err), 1);
  EXPECT_NE(err.str().find("at byte " + std::to_string(chunk)), std::string::npos) << err.str();
  std::stringstream pout, perr;
  EXPECT_EQ(run_plot({path("m.mcap"), path("m.svg"), ""}, pout, perr), 1);
  EXPECT_NE(perr.str().find("at byte " + std::to_string(chunk)), std::string::npos) << perr.str();
}

TEST_F(RecordingCli, FilesThatAreNoRecordingAreRefusedByWhatTheyAre) {
  for (const auto& [name, bytes] : {std::pair<std::string, std::string>{"empty.mcap", ""},
                                    {"text.mcap", "round,error\n1,0.5\n"},
                                    {"old.swarmrec", std::string("\x17\x0a\x15silentswarm-recording\x10\x03", 27)}}) {
    std::ofstream(path(name), std::ios::binary) << bytes;
    std::stringstream out, err;
    EXPECT_EQ(run_info(info(path(name)), out, err), 2) << name;
    EXPECT_NE(err.str().find(name == "old.swarmrec" ? ".swarmrec recording" : "not an MCAP file"), std::string::npos) << err.str();
    std::stringstream pout, perr;
    EXPECT_EQ(run_plot({path(name), path("x.svg"), ""}, pout, perr), 2) << name;
  }
  std::stringstream out, err;
  EXPECT_EQ(run_plot({path("missing.mcap"), path("x.svg"), ""}, out, err), 2);
  EXPECT_NE(err.str().find("cannot open"), std::string::npos) << err.str();
}

TEST_F(RecordingCli, InfoCountsTopicsAndListsEveryMessageAsJsonWithinTheRange) {
  write_recording(path("m.mcap"), true);
  std::stringstream out, err;
  ASSERT_EQ(run_info(info(path("m.mcap"), false, true), out, err), 0) << err.str();
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["metadata"]["silentswarm"]["domain"], "7");
  EXPECT_EQ(j["topics"]["swarm/formation_status"]["messages"], static_cast<int>(offline_.rounds.size()) - 1);
  EXPECT_EQ(j["topics"]["sim/ground_truth"]["messages"], static_cast<int>(10 * offline_.rounds.size()));
  EXPECT_EQ(j["topics"]["sim/ground_truth"]["schema"], "swarm::msg::GroundTruth");
  EXPECT_TRUE(j["indexed"].get<bool>());
  EXPECT_EQ(j["attachments"][0]["name"], "cumcm-q1-3.textproto");
  std::stringstream lines, err2;
  ASSERT_EQ(run_info(info(path("m.mcap"), true), lines, err2), 0);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    const auto s = nlohmann::json::parse(line);
    EXPECT_TRUE(s.contains("log_time") && s.contains("publish_time") && s.contains("sequence") && s["sample"].is_object()) << line;
  }
  EXPECT_EQ(n, j["messages"].get<int>());

  // --topics and --end: the statuses of the first 21.5 ms (round 0's poses at 0..9 ms from the first
  // message, round 1's status at 10 ms, its poses, round 2's status at 21 ms, round 3's at 32 ms).
  InfoOptions some = info(path("m.mcap"), true);
  some.range.topics = {"swarm/formation_status"};
  some.range.end_s = 0.0215;
  std::stringstream sl, se;
  ASSERT_EQ(run_info(some, sl, se), 0) << se.str();
  std::vector<nlohmann::json> got;
  for (std::string line; std::getline(sl, line);) got.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1]["sample"]["round"], 2);
  some.range.topics = {"swarm/nothing"};
  std::stringstream bl, be;
  EXPECT_EQ(run_info(some, bl, be), 2);
  EXPECT_NE(be.str().find("no topic 'swarm/nothing' (it holds: swarm/emitter_schedule"), std::string::npos) << be.str();

  // echo --from: the same samples as info --samples, one topic.
  std::stringstream eo, ee;
  ASSERT_EQ(run_echo_recording(path("m.mcap"), "swarm/formation_status", {}, 0, eo, ee), 0) << ee.str();
  std::string first;
  std::getline(eo, first);
  EXPECT_EQ(nlohmann::json::parse(first), got[0]["sample"]);
}

TEST_F(RecordingCli, PlotWithinARangeDrawsTheRoundsInIt) {
  write_recording(path("m.mcap"), true);
  // Round 1's status is at 10 ms from the first message, round 2's at 21 ms: up to 15 ms, rounds 0 and 1.
  PlotOptions o{path("m.mcap"), path("m.svg"), ""};
  o.range.end_s = 0.015;
  const RecordedMission some = recorded_mission(o.input, "", o.range);
  EXPECT_EQ(some.mission.rounds.size(), 2u);
  EXPECT_LT(some.mission.rounds.size(), offline_.rounds.size());
  std::stringstream out, err;
  EXPECT_EQ(run_plot(o, out, err), 0) << err.str();
}

TEST_F(RecordingCli, EmissionsNamesWhoEmittedWhenAndWhoWasScheduledButSilent) {
  {
    RecordingFile f(path("e.mcap"), {7, "recording_cli_test", ""});
    std::uint64_t t = kT0;
    auto schedule = [&](std::uint32_t round, std::vector<std::int32_t> emitters) {
      msg::EmitterSchedule s;
      s.round(round);
      s.emitters(emitters);
      for (int d = 0; d < 5; ++d) {
        msg::DronePrior p;
        p.drone(d);
        s.participants().push_back(p);
      }
      t += 1000;
      f.write(dds::kEmitterSchedule, s, t, t);
    };
    auto announce = [&](std::uint32_t round, std::uint32_t signal, std::int32_t emitter) {
      msg::EmitterAnnouncement a;
      a.round(round);
      a.signal(signal);
      a.emitter(emitter);
      t += 1000;
      f.write(dds::kEmitterAnnouncement, a, t, t);
    };
    schedule(1, {0, 1, 2});
    announce(1, 11, 0);
    announce(1, 12, 1);
    announce(1, 13, 2);
    announce(1, 13, 2);  // the same signal again (a durable sample re-sent): one emission
    schedule(2, {0, 3});
    announce(2, 21, 0);
    announce(2, 22, -1);  // anonymous
  }
  EmissionsReportOptions o;
  o.path = path("e.mcap");
  o.json = true;
  std::stringstream out, err;
  ASSERT_EQ(run_emissions_report(o, out, err), 0) << err.str();
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["rounds"], 2);
  EXPECT_EQ(j["emissions"], 5) << j.dump();
  EXPECT_EQ(j["anonymous"], 1);
  EXPECT_EQ(j["drone_rounds"], 10);
  EXPECT_DOUBLE_EQ(j["silent_percent"].get<double>(), 60.0) << "drone 0 emitted twice, 1 and 2 once: 4 of 10 drone-rounds";
  ASSERT_EQ(j["drones"].size(), 3u);
  EXPECT_EQ(j["drones"][0]["drone"], 0);
  EXPECT_EQ(j["drones"][0]["rounds"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(j["scheduled_not_announced"]["2"], nlohmann::json::array({3})) << "drone 3 was to emit in round 2";
  test::expect_tools_accept(path("e.mcap"));
  // A recording without schedules: nothing to report.
  write_recording(path("m.mcap"), true);
  o.path = path("m.mcap");
  std::stringstream o2, e2;
  EXPECT_EQ(run_emissions_report(o, o2, e2), 1);
  EXPECT_NE(e2.str().find("no emitter schedule"), std::string::npos) << e2.str();
}

}  // namespace
}  // namespace swarm::cli
