#include "swarm/control/worker_pool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <set>
#include <thread>
#include <vector>

namespace swarm::control {
namespace {

TEST(WorkerPool, EachIndexRunsOnceOnItsOwnThreadAndRunReturnsAfterAll) {
  WorkerPool pool(3);
  if (pool.helpers() < 3) GTEST_SKIP() << "only " << pool.helpers() << " threads could be started here";
  for (int run = 0; run < 200; ++run) {  // kept threads: every run reaches them again
    std::vector<std::atomic<int>> calls(4);
    std::vector<std::thread::id> ids(4);
    pool.run(4, [&](std::size_t i) {
      ids[i] = std::this_thread::get_id();
      std::this_thread::yield();
      ++calls[i];
    });
    for (const auto& c : calls) ASSERT_EQ(c.load(), 1) << "run " << run;
    EXPECT_EQ(ids[0], std::this_thread::get_id());  // the caller takes index 0
    EXPECT_EQ(std::set<std::thread::id>(ids.begin(), ids.end()).size(), 4u);
  }
}

TEST(WorkerPool, FewerWantedThanKeptLeavesTheOthersIdle) {
  WorkerPool pool(3);
  std::atomic<int> calls{0};
  std::atomic<std::size_t> highest{0};
  for (int run = 0; run < 50; ++run)
    pool.run(2, [&](std::size_t i) {
      ++calls;
      std::size_t h = highest;
      while (i > h && !highest.compare_exchange_weak(h, i)) {
      }
    });
  EXPECT_EQ(calls.load(), 100);
  EXPECT_EQ(highest.load(), 1u);
}

TEST(WorkerPool, RunsOfDifferentSizesTakeTheHelpersThatSatOutBefore) {
  WorkerPool pool(3);
  for (int run = 0; run < 100; ++run) {
    const std::size_t n = 1 + static_cast<std::size_t>(run % 4);  // 1, 2, 3, 4, 1, …: a helper sits out, then joins
    std::vector<std::atomic<int>> calls(4);
    pool.run(n, [&](std::size_t i) { ++calls[i]; });
    for (std::size_t i = 0; i < 4; ++i) ASSERT_EQ(calls[i].load(), i < std::min(n, pool.helpers() + 1) ? 1 : 0) << "run " << run << " index " << i;
  }
}

TEST(WorkerPool, TheCallersExceptionComesAfterTheHelpersFinished) {
  WorkerPool pool(2);
  std::atomic<int> finished{0};
  EXPECT_THROW(pool.run(3,
                        [&](std::size_t i) {
                          if (i == 0) throw std::runtime_error("caller's share");
                          std::this_thread::sleep_for(std::chrono::milliseconds(5));
                          ++finished;
                        }),
               std::runtime_error);
  EXPECT_EQ(finished.load(), static_cast<int>(pool.helpers()));
  std::atomic<int> calls{0};
  pool.run(3, [&](std::size_t) { ++calls; });  // still usable
  EXPECT_EQ(calls.load(), static_cast<int>(pool.helpers()) + 1);
}

TEST(WorkerPool, MoreWantedThanKeptRunsOnlyWhatItHas) {
  WorkerPool none(0);
  std::vector<std::size_t> seen;
  none.run(4, [&](std::size_t i) { seen.push_back(i); });
  EXPECT_EQ(seen, std::vector<std::size_t>{0});  // the caller alone: work that hands itself out still finishes
  WorkerPool one(1);
  std::atomic<int> calls{0};
  one.run(8, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls.load(), 2);
}

}  // namespace
}  // namespace swarm::control
