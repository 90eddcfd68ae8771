// The channel table (services/swarmctl/channels.hpp) is the one list the recorder, replay, echo and
// info iterate: every topic of swarm.idl must be in it once, with a recording field of its own that
// a sample survives, and that info can print.
#include "channels.hpp"
#include "info_command.hpp"
#include "recording_convert.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace swarm::cli {
namespace {

TEST(Channels, EveryTopicOnceWithARecordingFieldOfItsOwn) {
  std::set<std::string> names;
  std::set<int> fields;
  int count = 0;
  for_each_channel([&](const auto& c) {
    ++count;
    names.insert(std::string(c.topic.name));
    // A default sample in, through its field, out again: the field is the channel's alone.
    recording::Record r;
    *(r.*c.set)() = to_proto(typename std::decay_t<decltype(c)>::Sample{});
    EXPECT_TRUE((r.*c.has)()) << c.topic.name;
    fields.insert(static_cast<int>(r.sample_case()));
    EXPECT_FALSE(record_sample_json(r).is_null()) << c.topic.name << ": info cannot print it";
  });
  EXPECT_EQ(count, 9);
  EXPECT_EQ(names.size(), 9u) << "a topic listed twice";
  EXPECT_EQ(fields.size(), 9u) << "two channels share a recording field";
  for (const char* t : {"swarm/emitter_schedule", "swarm/emitter_announcement", "swarm/bearing_measurement", "swarm/position_estimate",
                        "swarm/motion_commands", "swarm/imu_state", "swarm/formation_status", "sim/ground_truth", "sim/emission"})
    EXPECT_TRUE(names.count(t)) << t;
}

TEST(Channels, TheRecordedImuStateReadsBackFieldByField) {
  msg::ImuState m;
  m.drone(3);
  m.step(41);
  m.speed_mps(12.5);
  m.heading_rad(-0.25);
  m.stamp_ns(123456789);
  const msg::ImuState back = from_proto(to_proto(m));
  EXPECT_EQ(back.drone(), 3);
  EXPECT_EQ(back.step(), 41u);
  EXPECT_EQ(back.speed_mps(), 12.5);
  EXPECT_EQ(back.heading_rad(), -0.25);
  EXPECT_EQ(back.stamp_ns(), 123456789);
}

}  // namespace
}  // namespace swarm::cli
