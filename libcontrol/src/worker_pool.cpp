#include "swarm/control/worker_pool.hpp"

#include <algorithm>
#include <exception>
#include <system_error>

namespace swarm::control {

WorkerPool::WorkerPool(std::size_t helpers) {
  threads_.reserve(helpers);  // no reallocation that could fail with threads already running
  for (std::size_t i = 1; i <= helpers; ++i) {
    try {
      threads_.emplace_back([this, i] { serve(i); });
    } catch (const std::system_error&) {
      break;  // no thread to be had: the caller does the rest
    }
  }
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void WorkerPool::run(std::size_t n, const std::function<void(std::size_t)>& work) {
  const std::size_t helpers = n > 1 ? std::min(n - 1, threads_.size()) : 0;
  if (helpers > 0) {
    {
      std::lock_guard lock(mutex_);
      work_ = &work;
      wanted_ = helpers;
      running_ = helpers;
      ++generation_;
    }
    start_.notify_all();
  }
  // The helpers are waited for even if the caller's share throws: they use `work`.
  std::exception_ptr failed;
  try {
    work(0);
  } catch (...) {
    failed = std::current_exception();
  }
  if (helpers > 0) {
    std::unique_lock lock(mutex_);
    finished_.wait(lock, [&] { return running_ == 0; });
    work_ = nullptr;
  }
  if (failed) std::rethrow_exception(failed);
}

void WorkerPool::serve(std::size_t index) {
  std::uint64_t seen = 0;
  std::unique_lock lock(mutex_);
  while (true) {
    start_.wait(lock, [&] { return stop_ || generation_ != seen; });
    if (stop_) return;
    seen = generation_;
    if (index > wanted_) continue;
    const auto* work = work_;
    lock.unlock();
    (*work)(index);
    lock.lock();
    if (--running_ == 0) finished_.notify_one();
  }
}

}  // namespace swarm::control
