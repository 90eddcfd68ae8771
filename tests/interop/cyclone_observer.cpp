// A second vendor watching a mission: Cyclone DDS, built from the same swarm.idl by idlc, subscribes
// to swarm/position_estimates and swarm/formation_status and prints every estimate (an entry of a
// round's sample) and every status as a JSON line
// ({"topic": ..., fields}), until a converged (or failed) status, then for --linger seconds more.
//
//   cyclone_observer --domain D [--timeout S] [--linger S] [--partition P]
// Exit 0 after a final status, 1 on timeout, 2 on a DDS error. Discovery (and DDS Security) is
// whatever CYCLONEDDS_URI says (the tests use deploy/cyclonedds/loopback.xml). --partition: the
// readers' partition ("*" reads a secure mission, whose writers each publish in their own).

#include "cyclone_qos.hpp"
#include "swarm.h"

#include <dds/dds.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <type_traits>

namespace {

using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

ordered_json number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json to_json(const swarm_msg_PositionEstimate& e) {
  return {{"topic", "swarm/position_estimates"}, {"drone", e.drone},          {"round", e.round},
          {"status", static_cast<int>(e.status)},  {"x", number(e.position.x)}, {"y", number(e.position.y)},
          {"confirmed", e.confirmed},             {"stamp_ns", e.stamp_ns}};
}

void print(const swarm_msg_PositionEstimates& b) {
  for (uint32_t k = 0; k < b.estimates._length; ++k) std::cout << to_json(b.estimates._buffer[k]).dump() << "\n";
}

ordered_json to_json(const swarm_msg_FormationStatus& s);
void print(const swarm_msg_FormationStatus& s) { std::cout << to_json(s).dump() << "\n"; }

ordered_json to_json(const swarm_msg_FormationStatus& s) {
  ordered_json emitters = ordered_json::array();
  for (uint32_t k = 0; k < s.emitters._length; ++k) emitters.push_back(s.emitters._buffer[k]);
  return {{"topic", "swarm/formation_status"},  {"round", s.round},
          {"phase", static_cast<int>(s.phase)},   {"emitters", emitters},
          {"drones", s.drones._length},           {"max_estimated_error_m", number(s.max_estimated_error_m)},
          {"emissions_total", s.emissions_total}, {"converged", s.converged}};
}

// Takes everything available on `reader`; returns whether a final status was among it.
template <class T>
bool drain(dds_entity_t reader) {
  constexpr int kMax = 32;
  void* samples[kMax] = {};
  dds_sample_info_t infos[kMax];
  bool final_status = false;
  for (;;) {
    const int n = dds_take(reader, samples, infos, kMax, kMax);
    if (n <= 0) break;
    for (int k = 0; k < n; ++k) {
      if (!infos[k].valid_data) continue;
      const T& sample = *static_cast<const T*>(samples[k]);
      print(sample);
      if constexpr (std::is_same_v<T, swarm_msg_FormationStatus>)
        final_status = final_status || sample.phase == swarm_msg_PHASE_CONVERGED || sample.phase == swarm_msg_PHASE_FAILED;
    }
    dds_return_loan(reader, samples, n);
  }
  std::cout.flush();
  return final_status;
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  double timeout_s = 60, linger_s = 0.5;
  std::string partition;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string a = argv[k];
    if (a == "--domain") domain = std::atoi(argv[k + 1]);
    else if (a == "--timeout") timeout_s = std::atof(argv[k + 1]);
    else if (a == "--linger") linger_s = std::atof(argv[k + 1]);
    else if (a == "--partition") partition = argv[k + 1];
  }
  if (domain < 0 || domain > 232) {
    std::cerr << "usage: cyclone_observer --domain D [--timeout S] [--linger S] [--partition P]\n";
    return 2;
  }
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant < 0) {
    std::cerr << "cyclone_observer: " << dds_strretcode(participant) << "\n";
    return 2;
  }
  const dds_entity_t estimates_topic = dds_create_topic(participant, &swarm_msg_PositionEstimates_desc, "swarm/position_estimates", nullptr, nullptr);
  const dds_entity_t status_topic = dds_create_topic(participant, &swarm_msg_FormationStatus_desc, "swarm/formation_status", nullptr, nullptr);
  const auto estimates_qos = swarm::interop::topic_qos(4), status_qos = swarm::interop::topic_qos(1);
  dds_entity_t subscriber = participant;
  if (!partition.empty()) {
    const swarm::interop::Qos sub(dds_create_qos());
    dds_qset_partition1(sub.get(), partition.c_str());
    subscriber = dds_create_subscriber(participant, sub.get(), nullptr);
  }
  const dds_entity_t estimates = dds_create_reader(subscriber, estimates_topic, estimates_qos.get(), nullptr);
  const dds_entity_t status = dds_create_reader(subscriber, status_topic, status_qos.get(), nullptr);
  if (estimates < 0 || status < 0) {
    std::cerr << "cyclone_observer: cannot create readers: " << dds_strretcode(estimates < 0 ? estimates : status) << "\n";
    dds_delete(participant);
    return 2;
  }
  const dds_entity_t waitset = dds_create_waitset(participant);
  dds_set_status_mask(estimates, DDS_DATA_AVAILABLE_STATUS);
  dds_set_status_mask(status, DDS_DATA_AVAILABLE_STATUS);
  dds_waitset_attach(waitset, estimates, estimates);
  dds_waitset_attach(waitset, status, status);

  const auto deadline = Clock::now() + std::chrono::milliseconds(static_cast<long>(timeout_s * 1000));
  std::optional<Clock::time_point> stop_at;
  while (Clock::now() < (stop_at ? *stop_at : deadline)) {
    dds_waitset_wait(waitset, nullptr, 0, DDS_MSECS(50));
    drain<swarm_msg_PositionEstimates>(estimates);
    if (drain<swarm_msg_FormationStatus>(status) && !stop_at)
      stop_at = Clock::now() + std::chrono::milliseconds(static_cast<long>(linger_s * 1000));
  }
  dds_delete(participant);  // deletes its readers, topics and the waitset
  if (!stop_at) std::cerr << "cyclone_observer: no final formation status within " << timeout_s << " s\n";
  return stop_at ? 0 : 1;
}
