// The channel table (services/swarmctl/channels.hpp) is the one list the recorder, replay, echo and
// info iterate: every topic of swarm.idl must be in it once, with a recording field of its own that
// a sample survives, and that info can print.
#include "channels.hpp"
#include "info_command.hpp"
#include "recording_convert.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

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
  for (const char* t : {"swarm/emitter_schedule", "swarm/emitter_announcement", "swarm/bearing_measurement", "swarm/position_estimates",
                        "swarm/motion_commands", "swarm/imu_state", "swarm/formation_status", "sim/ground_truth", "sim/emission"})
    EXPECT_TRUE(names.count(t)) << t;
}

TEST(Channels, ARoundsEstimatesAndCommandsReadBackEntryByEntry) {
  msg::PositionEstimates estimates;
  estimates.round(7);
  estimates.stamp_ns(11);
  for (int id : {2, 5}) {
    msg::PositionEstimate e;
    e.drone(id);
    e.round(7);
    e.status(msg::ESTIMATE_OK);
    e.position().x(10.0 * id);
    e.position().y(-1.5);
    e.cov_xx(0.25);
    estimates.estimates().push_back(e);
  }
  const msg::PositionEstimates e = from_proto(to_proto(estimates));
  EXPECT_EQ(e.round(), 7u);
  EXPECT_EQ(e.stamp_ns(), 11);
  ASSERT_EQ(e.estimates().size(), 2u);
  EXPECT_EQ(e.estimates()[1].drone(), 5);
  EXPECT_EQ(e.estimates()[1].position().x(), 50.0);
  EXPECT_EQ(e.estimates()[1].position().y(), -1.5);
  EXPECT_EQ(e.estimates()[0].cov_xx(), 0.25);
  EXPECT_EQ(e.estimates()[0].status(), msg::ESTIMATE_OK);

  msg::MotionCommands commands;
  commands.round(3);
  commands.step(40);
  msg::MotionCommand c;
  c.drone(4);
  c.kind(msg::COMMAND_VELOCITY);
  c.step(40);
  c.speed_mps(9.5);
  c.yaw_rate_rad_s(-0.01);
  commands.commands().push_back(c);
  const msg::MotionCommands back = from_proto(to_proto(commands));
  EXPECT_EQ(back.round(), 3u);
  EXPECT_EQ(back.step(), 40u);
  ASSERT_EQ(back.commands().size(), 1u);
  EXPECT_EQ(back.commands()[0].drone(), 4);
  EXPECT_EQ(back.commands()[0].kind(), msg::COMMAND_VELOCITY);
  EXPECT_EQ(back.commands()[0].speed_mps(), 9.5);
  EXPECT_EQ(back.commands()[0].yaw_rate_rad_s(), -0.01);
}

// The integrity of a round survives a recording: each estimate's level and state, and the status's
// per-drone fix, level and state and its counts.
TEST(Channels, IntegrityFieldsReadBack) {
  msg::PositionEstimates estimates;
  msg::PositionEstimate e;
  e.drone(3);
  e.protection_level_m(1.25);
  e.integrity(msg::INTEGRITY_UNAVAILABLE);
  estimates.estimates().push_back(e);
  const msg::PositionEstimates eb = from_proto(to_proto(estimates));
  ASSERT_EQ(eb.estimates().size(), 1u);
  EXPECT_EQ(eb.estimates()[0].protection_level_m(), 1.25);
  EXPECT_EQ(eb.estimates()[0].integrity(), msg::INTEGRITY_UNAVAILABLE);

  msg::FormationStatus st;
  st.alerts(2);
  st.unavailable(5);
  st.reacquired({4, 7});
  msg::DroneStatus d;
  d.drone(4);
  d.assessed(true);
  d.fix().x(12.5);
  d.fix().y(-3.0);
  d.protection_level_m(0.75);
  d.integrity(msg::INTEGRITY_ALERT);
  st.drones().push_back(d);
  const msg::FormationStatus sb = from_proto(to_proto(st));
  EXPECT_EQ(sb.alerts(), 2u);
  EXPECT_EQ(sb.unavailable(), 5u);
  EXPECT_EQ(sb.reacquired(), (std::vector<std::int32_t>{4, 7}));
  ASSERT_EQ(sb.drones().size(), 1u);
  EXPECT_TRUE(sb.drones()[0].assessed());
  EXPECT_EQ(sb.drones()[0].fix().x(), 12.5);
  EXPECT_EQ(sb.drones()[0].fix().y(), -3.0);
  EXPECT_EQ(sb.drones()[0].protection_level_m(), 0.75);
  EXPECT_EQ(sb.drones()[0].integrity(), msg::INTEGRITY_ALERT);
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
