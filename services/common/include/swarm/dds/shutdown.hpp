#pragma once
// SIGINT/SIGTERM become an orderly stop: call block_shutdown_signals() first thing in main (before
// any thread exists, so every thread inherits the mask), then stop_on_signal() hands the signal to
// a watcher thread that runs the callback. The service then returns from its loop and deletes its
// participant, which removes its shared-memory segments.

#include <functional>
#include <thread>

namespace swarm::dds {

void block_shutdown_signals();

class SignalWatcher {
 public:
  explicit SignalWatcher(std::function<void(int signal)> on_signal);
  ~SignalWatcher();
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;

 private:
  std::thread thread_;
};

}  // namespace swarm::dds
