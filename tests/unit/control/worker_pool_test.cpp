#include "swarm/control/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>
#include <vector>

namespace swarm::control {
namespace {

TEST(WorkerPool, EachIndexRunsOnceOnItsOwnThreadAndRunReturnsAfterAll) {
  WorkerPool pool(3);
  ASSERT_EQ(pool.helpers(), 3u);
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
