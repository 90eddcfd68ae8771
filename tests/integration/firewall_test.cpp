// The firewall, enforced: positioning and formation neither contain libsim nor read sim/ topics.
// Each check has a positive control (swarm-drone does both), so a broken check cannot pass.
#include "mission_harness.hpp"

#include <cstdio>

namespace swarm::test {
namespace {

using namespace std::chrono_literals;

// Defined symbols of an executable in namespace swarm::sim (what linking libsim would bring).
int sim_symbols(const std::string& binary) {
  const std::string cmd = "nm -C --defined-only " + kBin + "/" + binary + " 2>/dev/null | grep -c 'swarm::sim::'";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  int n = -1;
  if (std::fscanf(p, "%d", &n) != 1) n = -1;
  ::pclose(p);
  return n;
}

TEST(Firewall, PositioningAndFormationDoNotLinkLibsim) {
  EXPECT_GT(sim_symbols("swarm-drone"), 0) << "control: the simulated drone does link libsim";
  EXPECT_EQ(sim_symbols("swarm-positioning"), 0);
  EXPECT_EQ(sim_symbols("swarm-formation"), 0);
}

TEST(Firewall, PositioningAndFormationDoNotSubscribeToSimTopics) {
  Harness h;
  dds::ParticipantOptions po;
  po.domain = h.domain();
  po.name = "firewall probe";
  dds::Participant probe(po);
  auto truth = probe.writer(dds::kGroundTruth);
  auto measurements = probe.writer(dds::kBearingMeasurement);
  h.positioning("cumcm-q1-3.textproto");
  h.formation("cumcm-q1-3.textproto", {"--start-timeout-ms", "60000"});
  auto wait_for = [](const std::function<bool()>& done, std::chrono::milliseconds limit) {
    const auto until = Clock::now() + limit;
    while (Clock::now() < until && !done()) std::this_thread::sleep_for(20ms);
    return done();
  };
  // Discovery works (positioning reads measurements) ...
  ASSERT_TRUE(wait_for([&] { return measurements.matched() == 1; }, 10s));
  // ... and, given time, nobody of the two reads the simulated truth.
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(truth.matched(), 0);
  // Control: a simulated drone does (its sensor measures the emitters' truth).
  h.drone("cumcm-q1-3.textproto", 4);
  EXPECT_TRUE(wait_for([&] { return truth.matched() == 1; }, 10s));
}

}  // namespace
}  // namespace swarm::test
