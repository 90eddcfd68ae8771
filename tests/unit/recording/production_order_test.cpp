// Replay order: records come back by their producers' stamps, a late-received sample goes back to
// where it was produced, clock skew cannot push a sample past its arrival, and the reorder window
// bounds what is held.
#include "swarm/recording/production_order.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <utility>
#include <vector>

namespace swarm::recording {
namespace {

namespace fs = std::filesystem;
constexpr std::int64_t kStart = 1'800'000'000'000'000'000;  // the recording's start, Unix ns
constexpr std::int64_t kMs = 1'000'000;

class ProductionOrderTest : public ::testing::Test {
 protected:
  void SetUp() override { file_ = (fs::temp_directory_path() / ("swarm-order-test-" + std::to_string(::getpid()) + ".swarmrec")).string(); }
  void TearDown() override { fs::remove(file_); }

  // Measurements of round `round` by `receiver`, produced at `produced_ms`, received at `received_ms`.
  void write(const std::vector<std::pair<std::int64_t, std::int64_t>>& produced_received_ms) {
    Header h;
    h.set_start_unix_ns(kStart);
    RecordingWriter w(file_, h);
    int receiver = 0;
    for (const auto& [produced, received] : produced_received_ms) {
      Record r;
      r.set_receive_ns(received * kMs);
      r.set_topic("swarm/bearing_measurement");
      r.mutable_bearing_measurement()->set_receiver(receiver++);
      r.mutable_bearing_measurement()->set_stamp_ns(kStart + produced * kMs);
      w.append(r);
    }
  }

  // Receivers in replay order, with their due times in ms.
  std::vector<std::pair<int, std::int64_t>> replay(std::int64_t window_ms, std::size_t* held = nullptr) {
    RecordingReader reader(file_);
    EXPECT_FALSE(reader.error());
    ProductionOrder order(reader, window_ms * kMs);
    std::vector<std::pair<int, std::int64_t>> out;
    Record r;
    std::int64_t due = 0;
    while (order.next(r, due)) out.emplace_back(r.bearing_measurement().receiver(), due / kMs);
    if (held) *held = order.max_held();
    return out;
  }

  std::string file_;
};

TEST_F(ProductionOrderTest, ALateReceivedSampleIsReplayedWhereItWasProduced) {
  // Receiver 3 was produced at 12 ms with the others but reached the recorder 2.6 s later.
  write({{10, 11}, {11, 12}, {13, 14}, {20, 21}, {12, 2612}});
  const std::vector<std::pair<int, std::int64_t>> want{{0, 10}, {1, 11}, {4, 12}, {2, 13}, {3, 20}};
  EXPECT_EQ(replay(5000), want);
}

TEST_F(ProductionOrderTest, AProducerClockAheadOfTheRecorderNeverDelaysASamplePastItsArrival) {
  // Receiver 1's stamp says 500 ms, after it arrived (12 ms): it is due when it arrived.
  // Receiver 2 was stamped before the recording began (a durable sample): due at the start.
  write({{10, 11}, {500, 12}, {-300, 13}});
  const std::vector<std::pair<int, std::int64_t>> want{{2, 0}, {0, 10}, {1, 12}};
  EXPECT_EQ(replay(5000), want);
}

TEST_F(ProductionOrderTest, TheWindowBoundsWhatIsHeldAndKeepsLaterSamplesInReceiveOrder) {
  // 100 samples 10 ms apart, in order, and a straggler produced at 0 arriving at 990 ms.
  std::vector<std::pair<std::int64_t, std::int64_t>> samples;
  for (int k = 0; k < 100; ++k) samples.emplace_back(k * 10 + 5, k * 10 + 6);
  samples.emplace_back(0, 996);
  write(samples);
  std::size_t held = 0;
  const auto wide = replay(5000, &held);
  ASSERT_EQ(wide.size(), 101u);
  EXPECT_EQ(wide.front(), std::make_pair(100, std::int64_t{0})) << "within the window: back to its production time";
  EXPECT_EQ(held, 101u);
  const auto narrow = replay(50, &held);
  ASSERT_EQ(narrow.size(), 101u);
  EXPECT_LE(held, 7u) << "a 50 ms window holds about 50 ms of samples";
  EXPECT_EQ(narrow[95].first, 100) << "beyond the window the straggler stays near its receive position";
}

}  // namespace
}  // namespace swarm::recording
