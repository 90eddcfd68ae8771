#pragma once
// Threads kept for work that is handed out many times a second (the emitter policy scores a stage's
// candidate sets in parallel every round): starting a thread per call costs more than the work at
// 10 drones (docs/results/2026-12-22-solver-benchmarks.md), while waking a kept thread costs a few
// microseconds.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace swarm::control {

class WorkerPool {
 public:
  // Starts up to `helpers` threads; fewer when the system refuses one (a container's limit).
  explicit WorkerPool(std::size_t helpers);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Runs work(0) on the calling thread and work(1) … work(n − 1) on kept threads, n at most
  // helpers() + 1, and returns when every one has returned. Only the caller's share may throw (it is
  // rethrown after the others finished); the helpers' must not. One run at a time.
  void run(std::size_t n, const std::function<void(std::size_t)>& work);
  [[nodiscard]] std::size_t helpers() const { return threads_.size(); }

 private:
  void serve(std::size_t index);

  std::mutex mutex_;
  std::condition_variable start_, finished_;
  const std::function<void(std::size_t)>* work_ = nullptr;
  std::uint64_t generation_ = 0;  // one per run: a helper starts each run once
  std::size_t wanted_ = 0;        // helpers 1 … wanted_ take part in this run
  std::size_t running_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace swarm::control
