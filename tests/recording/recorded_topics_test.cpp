// Every topic in a recording, decoded two ways that share no code: the generated type support
// (what replay and plot use) and the run-time IDL reader (what echo and info --samples print). A
// sample that Fast DDS's serialiser wrote reads back field by field through both; every topic of
// topics.hpp is there once, with its type in swarm.idl.
#include "mcap_tools.hpp"
#include "recording_file.hpp"
#include "sample_json.hpp"
#include "swarm/recording/mcap_reader.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

namespace swarm::cli {
namespace {

namespace fs = std::filesystem;

TEST(RecordedTopics, EveryTopicOnceWithItsTypeInSwarmIdl) {
  std::set<std::string> names;
  int count = 0;
  dds::for_each_topic([&](const auto& t) {
    ++count;
    names.insert(std::string(t.name));
    EXPECT_NE(build_schema().find(dds::type_name(t)), nullptr) << t.name << ": " << dds::type_name(t);
    // A default sample through the IDL reader: every topic prints.
    EXPECT_TRUE(sample_json(t, typename std::decay_t<decltype(t)>::Type{}).is_object()) << t.name;
  });
  EXPECT_EQ(count, 9);
  EXPECT_EQ(names.size(), 9u) << "a topic listed twice";
  for (const char* t : {"swarm/emitter_schedule", "swarm/emitter_announcement", "swarm/bearing_measurement", "swarm/position_estimates",
                        "swarm/motion_commands", "swarm/imu_state", "swarm/formation_status", "sim/ground_truth", "sim/emission"})
    EXPECT_TRUE(names.count(t)) << t;
}

msg::PositionEstimates estimates() {
  msg::PositionEstimates m;
  m.round(7);
  m.stamp_ns(1'800'000'000'123'456'789);
  for (int id : {2, 5}) {
    msg::PositionEstimate e;
    e.drone(id);
    e.round(7);
    e.status(id == 2 ? msg::ESTIMATE_OK : msg::ESTIMATE_AMBIGUOUS_ASSIGNMENT);
    e.method(msg::METHOD_ML);
    e.position().x(10.0 * id + 0.1);
    e.position().y(-1.5);
    e.heading_rad(std::nan(""));
    e.cov_xx(0.25);
    e.protection_level_m(id == 2 ? 1.25 : std::numeric_limits<double>::infinity());
    e.integrity(msg::INTEGRITY_UNAVAILABLE);
    e.assignment().push_back([] {
      msg::SignalAssignment a;
      a.signal(900);
      a.emitter(4);
      return a;
    }());
    m.estimates().push_back(e);
  }
  return m;
}

TEST(RecordedTopics, ASampleFastDdsSerialisedReadsBackThroughBothDecoders) {
  const msg::PositionEstimates m = estimates();
  const auto j = sample_json(dds::kPositionEstimates, m);
  EXPECT_EQ(j["round"], 7);
  EXPECT_EQ(j["stamp_ns"].get<std::int64_t>(), 1'800'000'000'123'456'789);
  ASSERT_EQ(j["estimates"].size(), 2u);
  const auto& e = j["estimates"][1];
  EXPECT_EQ(e["drone"], 5);
  EXPECT_EQ(e["status"], "ESTIMATE_AMBIGUOUS_ASSIGNMENT");
  EXPECT_EQ(e["method"], "METHOD_ML");
  EXPECT_EQ(e["position"]["x"].get<double>(), 50.1);
  EXPECT_TRUE(e["heading_rad"].is_null()) << "NaN";
  EXPECT_TRUE(e["protection_level_m"].is_null()) << "inf";
  EXPECT_EQ(j["estimates"][0]["protection_level_m"].get<double>(), 1.25);
  EXPECT_EQ(e["integrity"], "INTEGRITY_UNAVAILABLE");
  EXPECT_EQ(e["assignment"][0]["signal"], 900);

  // Through a file and back as a typed sample.
  const std::string file = (fs::temp_directory_path() / ("swarm-topics-test-" + std::to_string(::getpid()) + ".mcap")).string();
  {
    RecordingFile f(file, {7, "recorded_topics_test", ""});
    f.write(dds::kPositionEstimates, m, 1000, 999);
    msg::FormationStatus st;
    st.alerts(2);
    st.reacquired({4, 7});
    msg::DroneStatus d;
    d.drone(4);
    d.fix().x(12.5);
    d.integrity(msg::INTEGRITY_ALERT);
    st.drones().push_back(d);
    f.write(dds::kFormationStatus, st, 2000, 1999);
  }
  const recording::McapReader r(file);
  ASSERT_TRUE(r.indexed());
  int n = 0;
  RecordingJson json;
  r.read({}, [&](const recording::Message& msg) {
    ++n;
    if (const auto back = decode(dds::kPositionEstimates, msg)) {
      ASSERT_EQ(back->estimates().size(), 2u);
      EXPECT_EQ(back->estimates()[1].position().x(), 50.1);
      EXPECT_TRUE(std::isnan(back->estimates()[1].heading_rad()));
      EXPECT_EQ(back->estimates()[0].status(), msg::ESTIMATE_OK);
      EXPECT_EQ(json(msg), j) << "the file's schema decodes as the build's";
      EXPECT_EQ(msg.header.publish_time, 999u);
    } else if (const auto s = decode(dds::kFormationStatus, msg)) {
      EXPECT_EQ(s->reacquired(), (std::vector<std::int32_t>{4, 7}));
      EXPECT_EQ(s->drones()[0].integrity(), msg::INTEGRITY_ALERT);
      EXPECT_EQ(json(msg)["drones"][0]["fix"]["x"].get<double>(), 12.5);
    } else {
      ADD_FAILURE() << msg.channel->topic;
    }
  });
  EXPECT_EQ(n, 2);
  EXPECT_EQ(r.channel("swarm/bearing_measurement")->metadata.at("dds.history"), "keep_last 4");
  EXPECT_EQ(r.channel("swarm/bearing_measurement")->metadata.at("dds.liveliness_lease_ms"), "1500");
  EXPECT_EQ(r.channel("sim/emission")->metadata.at("dds.type"), "swarm::msg::GroundTruth");
  EXPECT_EQ(r.schemas().size(), 8u) << "one schema per type: the two sim/ topics share GroundTruth's";
  test::expect_tools_accept(file);
  fs::remove(file);
}

TEST(RecordedTopics, ARecordingsOwnSchemaDecodesItEvenWhereTheBuildsDiffers) {
  // A recording whose schema is another version of the type: decoded with what the file says.
  const std::string file = (fs::temp_directory_path() / ("swarm-topics-old-" + std::to_string(::getpid()) + ".mcap")).string();
  {
    recording::McapWriter w(file);
    const auto s = w.add_schema("swarm::msg::ImuState", "omgidl", "module swarm { module msg { struct ImuState { long drone; double speed_mps; }; }; };");
    const auto c = w.add_channel(s, "swarm/imu_state", "cdr", {});
    const std::vector<std::uint8_t> cdr{0, 1, 0, 0, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x29, 0x40};  // drone 3, 12.5 m/s
    w.write({c, 1, 10, 10}, cdr);
  }
  const recording::McapReader r(file);
  RecordingJson decode;
  r.read({}, [&](const recording::Message& m) { EXPECT_EQ(decode(m).dump(), R"({"drone":3,"speed_mps":12.5})"); });
  fs::remove(file);
}

}  // namespace
}  // namespace swarm::cli
