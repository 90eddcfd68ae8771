#pragma once
// Before the formation's participant goes: the final status, the last commands and the last schedule
// must reach their readers. The status first (the scorer's verdict comes from it), then each writer
// with what is left of one budget, every one of them waited for: under 20 % loss the commands' wait
// can use up the budget, and a status waited for after them would be skipped (the scorer would
// report a converged mission as not scored).

#include <algorithm>
#include <chrono>

namespace swarm::formation_service {

template <class Status, class Commands, class Schedules>
bool flush_last_samples(Status& status, Commands& commands, Schedules& schedules,
                        std::chrono::milliseconds budget = std::chrono::milliseconds(4000)) {
  const auto until = std::chrono::steady_clock::now() + budget;
  auto left = [&] {
    return std::max(std::chrono::milliseconds(0), std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()));
  };
  bool delivered = status.wait_acknowledged(left());
  delivered = commands.wait_acknowledged(left()) && delivered;
  delivered = schedules.wait_acknowledged(left()) && delivered;
  return delivered;
}

}  // namespace swarm::formation_service
