// fastddsgen 2.x (with -typeobject) calls registerswarmTypes() from every constructor of every
// generated type, and its body re-adds all type objects to Fast DDS's TypeObjectFactory each time:
// map lookups and TypeIdentifier comparisons on every sample constructed or copied, a large share of
// every service's CPU (docs/results/2026-12-22-round-latency.md, "Profiles of the 100-drone round").
//
// The generated definition is compiled under another name (CMakeLists.txt renames it for
// swarmTypeObject.cxx only); this is the registerswarmTypes() the generated constructors call, and
// it registers once per process.
#include <mutex>

void swarm_register_types_uncached();

void registerswarmTypes() {
  static std::once_flag once;
  std::call_once(once, [] { swarm_register_types_uncached(); });
}
