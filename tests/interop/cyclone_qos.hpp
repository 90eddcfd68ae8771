#pragma once
// The QoS of SilentSwarm's topics (services/common/include/swarm/dds/topics.hpp, docs/design.md "Topics"),
// spelled with Cyclone DDS's C API: reliable, transient local, keep last `depth`, and for the
// drones' topics automatic liveliness with the 1.5 s lease. A Cyclone endpoint with these matches
// the Fast DDS ones.

#include <dds/dds.h>

#include <memory>

namespace swarm::interop {

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using Qos = std::unique_ptr<dds_qos_t, QosDeleter>;

inline Qos topic_qos(int depth, bool liveliness = false) {
  Qos q(dds_create_qos());
  dds_qset_reliability(q.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  if (liveliness) dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(1500));
  return q;
}

}  // namespace swarm::interop
