// Replay order: messages come back by their writers' source timestamps (publish time), a
// late-received sample goes back to where it was produced, clock skew cannot push a sample past its
// arrival, and the reorder window bounds what is held.
#include "swarm/recording/production_order.hpp"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

namespace swarm::recording {
namespace {

constexpr std::int64_t kStart = 1'800'000'000'000'000'000;  // the recording's start, Unix ns
constexpr std::int64_t kMs = 1'000'000;

// Messages numbered in push order (their sequence), produced at `produced_ms`, received at
// `received_ms` (from kStart), replayed through a window of `window_ms`: (sequence, due ms) in replay order.
std::vector<std::pair<int, std::int64_t>> replay(const std::vector<std::pair<std::int64_t, std::int64_t>>& produced_received_ms, std::int64_t window_ms,
                                                 std::size_t* held = nullptr) {
  mcap::Channel channel{1, 1, "swarm/bearing_measurement", "cdr", {}};
  ProductionOrder order(kStart, window_ms * kMs);
  std::vector<std::pair<int, std::int64_t>> out;
  DueMessage m;
  auto take = [&](bool draining) {
    while (order.pop(m, draining)) out.emplace_back(static_cast<int>(m.header.sequence), m.due_ns / kMs);
  };
  int k = 0;
  for (const auto& [produced, received] : produced_received_ms) {
    const std::uint8_t byte = static_cast<std::uint8_t>(k);
    Message msg{&channel, nullptr, {1, static_cast<std::uint32_t>(k++), static_cast<std::uint64_t>(kStart + received * kMs),
                                    static_cast<std::uint64_t>(kStart + produced * kMs)},
                std::span<const std::uint8_t>(&byte, 1)};
    order.push(msg);
    take(false);
  }
  take(true);
  if (held) *held = order.max_held();
  return out;
}

TEST(ProductionOrder, ALateReceivedSampleIsReplayedWhereItWasProduced) {
  // Message 4 was produced at 12 ms with the others but reached the recorder 2.6 s later.
  const std::vector<std::pair<int, std::int64_t>> want{{0, 10}, {1, 11}, {4, 12}, {2, 13}, {3, 20}};
  EXPECT_EQ(replay({{10, 11}, {11, 12}, {13, 14}, {20, 21}, {12, 2612}}, 5000), want);
}

TEST(ProductionOrder, AWriterClockAheadOfTheRecorderNeverDelaysASamplePastItsArrival) {
  // Message 1's publish time says 500 ms, after it arrived (12 ms): it is due when it arrived.
  // Message 2 was written before the recording began (a durable sample): due at the start.
  const std::vector<std::pair<int, std::int64_t>> want{{2, 0}, {0, 10}, {1, 12}};
  EXPECT_EQ(replay({{10, 11}, {500, 12}, {-300, 13}}, 5000), want);
}

TEST(ProductionOrder, TheWindowBoundsWhatIsHeldAndKeepsLaterSamplesInReceiveOrder) {
  // 100 samples 10 ms apart, in order, and a straggler produced at 0 arriving at 996 ms.
  std::vector<std::pair<std::int64_t, std::int64_t>> samples;
  for (int k = 0; k < 100; ++k) samples.emplace_back(k * 10 + 5, k * 10 + 6);
  samples.emplace_back(0, 996);
  std::size_t held = 0;
  const auto wide = replay(samples, 5000, &held);
  ASSERT_EQ(wide.size(), 101u);
  EXPECT_EQ(wide.front(), (std::pair<int, std::int64_t>{100, 0})) << "a 5 s window puts the straggler first";
  EXPECT_EQ(held, 101u);
  const auto narrow = replay(samples, 50, &held);
  ASSERT_EQ(narrow.size(), 101u);
  EXPECT_LE(held, 7u) << "a 50 ms window holds about 50 ms of samples";
  EXPECT_EQ(narrow[95].first, 100) << "beyond the window the straggler stays near its receive position";
}

TEST(ProductionOrder, AMessageWithoutAPublishTimeIsDueWhenItWasReceived) {
  mcap::Channel channel{1, 1, "t", "cdr", {}};
  ProductionOrder order(kStart, 0);
  const std::uint8_t byte = 0;
  order.push({&channel, nullptr, {1, 1, kStart + 40 * kMs, 0}, std::span<const std::uint8_t>(&byte, 1)});
  DueMessage m;
  ASSERT_TRUE(order.pop(m, true));
  EXPECT_EQ(m.due_ns, 40 * kMs);
  EXPECT_EQ(m.data, std::vector<std::uint8_t>{0});
}

}  // namespace
}  // namespace swarm::recording
