// swarmctl info / plot on recordings, in-process: a recording made from an offline mission plots the
// same rounds and scores `swarmctl simulate` reports; corrupt, cut and foreign files give a clear
// error (with the byte offset where there is one) and the documented exit code, never a crash.
#include "info_command.hpp"
#include "plot_command.hpp"
#include "recording_mission.hpp"
#include "swarm/recording/recording_file.hpp"
#include "swarm/scenario/scenario_file.hpp"
#include "swarm/sim/mission.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace swarm::cli {
namespace {

namespace fs = std::filesystem;
const std::string kScenario = std::string(SWARM_SOURCE_DIR) + "/scenarios/cumcm-q1-3.textproto";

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
  // drone's pose after it (emitting = false), with the scenario in the header when `with_scenario`.
  void write_recording(const std::string& file, bool with_scenario) const {
    recording::Header h;
    h.set_domain(7);
    h.set_recorder("recording_cli_test");
    if (with_scenario) {
      std::ifstream in(kScenario);
      std::stringstream text;
      text << in.rdbuf();
      h.set_scenario_name("cumcm-q1-3.textproto");
      h.set_scenario_text(text.str());
    }
    recording::RecordingWriter w(file, h);
    long t = 0;
    for (const sim::RoundRecord& r : offline_.rounds) {
      if (r.round > 0) {
        recording::Record rec;
        rec.set_receive_ns(t += 1000);
        rec.set_topic("swarm/formation_status");
        auto* st = rec.mutable_formation_status();
        st->set_round(static_cast<std::uint32_t>(r.round));
        for (int e : r.emitters) st->add_emitters(e);
        for (const auto& [id, p] : r.positions) {
          auto* d = st->add_drones();
          d->set_drone(id);
          d->set_state(recording::DRONE_OK);
        }
        st->set_max_estimated_error_m(r.max_estimated_error_m);
        st->set_emissions_total(static_cast<std::uint32_t>(r.emissions_total));
        const bool last = &r == &offline_.rounds.back();
        st->set_converged(last && offline_.converged);
        st->set_phase(last && offline_.converged ? recording::PHASE_CONVERGED : recording::PHASE_ADJUSTING);
        w.append(rec);
      }
      for (const auto& [id, p] : r.positions) {
        recording::Record rec;
        rec.set_receive_ns(t += 1000);
        rec.set_topic("sim/ground_truth");
        auto* g = rec.mutable_ground_truth();
        g->set_drone(id);
        g->set_round(static_cast<std::uint32_t>(r.round));
        g->set_x(p.x());
        g->set_y(p.y());
        w.append(rec);
      }
    }
  }

  fs::path dir_;
  sim::MissionResult offline_;
};

TEST_F(RecordingCli, ARecordedMissionPlotsTheRoundsAndScoresOfSimulate) {
  write_recording(path("m.swarmrec"), true);
  const RecordedMission rec = recorded_mission(path("m.swarmrec"));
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

  std::stringstream out, err;
  ASSERT_EQ(run_plot({path("m.swarmrec"), path("m.svg"), ""}, out, err), 0) << err.str();
  std::ifstream svg(path("m.svg"));
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("<svg ", 0), 0u);
  EXPECT_NE(text.find("</svg>"), std::string::npos);
  EXPECT_NE(text.find("round 2"), std::string::npos) << "a snapshot per round";
}

TEST_F(RecordingCli, ARecordingWithoutItsScenarioAsksForOne) {
  write_recording(path("m.swarmrec"), false);
  std::stringstream out, err;
  EXPECT_EQ(run_plot({path("m.swarmrec"), path("m.svg"), ""}, out, err), 2);
  EXPECT_NE(err.str().find("--scenario"), std::string::npos) << err.str();
  EXPECT_FALSE(fs::exists(path("m.svg")));
  std::stringstream out2, err2;
  EXPECT_EQ(run_plot({path("m.swarmrec"), path("m.svg"), kScenario}, out2, err2), 0) << err2.str();
}

TEST_F(RecordingCli, ACutRecordingIsPlottedUpToItsLastWholeRecordWithAWarning) {
  write_recording(path("m.swarmrec"), true);
  fs::resize_file(path("m.swarmrec"), fs::file_size(path("m.swarmrec")) - 5);  // inside the last pose
  std::stringstream out, err;
  EXPECT_EQ(run_plot({path("m.swarmrec"), path("m.svg"), ""}, out, err), 0) << err.str();
  EXPECT_NE(err.str().find("warning"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("byte"), std::string::npos) << "names where it was cut: " << err.str();
  std::stringstream iout, ierr;
  EXPECT_EQ(run_info(path("m.swarmrec"), false, false, false, iout, ierr), 0);
  EXPECT_NE(ierr.str().find("warning"), std::string::npos) << ierr.str();
}

TEST_F(RecordingCli, ACorruptRecordingNamesTheByteAndExitsOne) {
  write_recording(path("m.swarmrec"), true);
  const auto whole = fs::file_size(path("m.swarmrec"));
  {
    std::ofstream f(path("m.swarmrec"), std::ios::binary | std::ios::app);
    for (int k = 0; k < 12; ++k) f.put(static_cast<char>(0xff));  // a length prefix longer than any varint
  }
  for (const bool samples : {false, true}) {
    std::stringstream out, err;
    EXPECT_EQ(run_info(path("m.swarmrec"), samples, false, false, out, err), 1);
    EXPECT_NE(err.str().find("corrupt record at byte " + std::to_string(whole)), std::string::npos) << err.str();
  }
  std::stringstream out, err;
  EXPECT_EQ(run_plot({path("m.swarmrec"), path("m.svg"), ""}, out, err), 1);
  EXPECT_NE(err.str().find("corrupt record at byte " + std::to_string(whole)), std::string::npos) << err.str();
}

TEST_F(RecordingCli, FilesThatAreNoRecordingAreRefused) {
  for (const auto& [name, bytes] : {std::pair<std::string, std::string>{"empty.swarmrec", ""}, {"text.swarmrec", "round,error\n1,0.5\n"}}) {
    std::ofstream(path(name), std::ios::binary) << bytes;
    std::stringstream out, err;
    EXPECT_EQ(run_info(path(name), false, false, false, out, err), 2) << name;
    EXPECT_NE(err.str().find("recording"), std::string::npos) << err.str();
    std::stringstream pout, perr;
    EXPECT_EQ(run_plot({path(name), path("x.svg"), ""}, pout, perr), 2) << name;
  }
  std::stringstream out, err;
  EXPECT_EQ(run_plot({path("missing.swarmrec"), path("x.svg"), ""}, out, err), 2);
  EXPECT_NE(err.str().find("cannot open"), std::string::npos) << err.str();
}

TEST_F(RecordingCli, InfoCountsTopicsAndListsEverySampleAsJson) {
  write_recording(path("m.swarmrec"), true);
  std::stringstream out, err;
  ASSERT_EQ(run_info(path("m.swarmrec"), false, true, false, out, err), 0) << err.str();
  const auto j = nlohmann::json::parse(out.str());
  EXPECT_EQ(j["domain"], 7);
  EXPECT_EQ(j["topics"]["swarm/formation_status"], static_cast<int>(offline_.rounds.size()) - 1);
  EXPECT_EQ(j["topics"]["sim/ground_truth"], static_cast<int>(10 * offline_.rounds.size()));
  EXPECT_FALSE(j["truncated"].get<bool>());
  std::stringstream lines, err2;
  ASSERT_EQ(run_info(path("m.swarmrec"), true, false, false, lines, err2), 0);
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    const auto s = nlohmann::json::parse(line);
    EXPECT_TRUE(s.contains("receive_ns") && s.contains("topic") && s["sample"].is_object()) << line;
  }
  EXPECT_EQ(n, j["records"].get<int>());
}

}  // namespace
}  // namespace swarm::cli
