#pragma once
// A service's single thread of logic. DDS callbacks run on Fast DDS's threads; they only post work
// here, so service state is touched by one thread and needs no locks. While it runs it beats the
// health file (health.hpp), so a stuck logic thread shows as unhealthy.

#include "swarm/dds/health.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>

namespace swarm::dds {

class EventLoop {
 public:
  using Clock = std::chrono::steady_clock;

  void post(std::function<void()> work) {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::move(work));
    }
    cv_.notify_one();
  }

  // Runs on the logic thread whenever the queue has run dry (before the loop waits): work that is
  // cheaper done once for a burst of samples than once per sample (a state file written once).
  void on_idle(std::function<void()> idle) { idle_ = std::move(idle); }

  // Runs posted work until `deadline` or until `done()` holds after a piece of work; returns false
  // once stop() was called.
  bool run_until(Clock::time_point deadline, const std::function<bool()>& done = {}) {
    std::unique_lock lock(mutex_);
    while (!stopped_) {
      if (Clock::now() >= health::next_beat()) {  // the file write happens outside the lock
        lock.unlock();
        health::beat();
        lock.lock();
        continue;
      }
      if (done && done()) return true;
      if (queue_.empty() && idle_ && pending_idle_) {
        pending_idle_ = false;
        lock.unlock();
        idle_();
        lock.lock();
        continue;
      }
      if (queue_.empty()) {
        const auto wake = std::min(deadline, health::next_beat());
        if (cv_.wait_until(lock, wake, [&] { return stopped_ || !queue_.empty(); })) continue;
        if (wake < deadline) continue;  // only a beat was due
        return true;                    // deadline
      }
      auto work = std::move(queue_.front());
      queue_.pop_front();
      pending_idle_ = true;
      lock.unlock();
      work();
      lock.lock();
    }
    return false;
  }

  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopped_ = true;
    }
    cv_.notify_all();
  }

  [[nodiscard]] bool stopped() const {
    std::lock_guard lock(mutex_);
    return stopped_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> queue_;
  std::function<void()> idle_;
  bool pending_idle_ = false;  // work ran since the idle hook last did
  bool stopped_ = false;
};

}  // namespace swarm::dds
