// The firewall, enforced: positioning, formation and the aircraft's drone agent neither contain
// libsim nor read sim/ topics. Each check has a positive control (swarm-drone-sim does both), so a
// broken check cannot pass.
#include "mission_harness.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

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

TEST(Firewall, PositioningFormationAndTheAircraftsDroneAgentDoNotLinkLibsim) {
  EXPECT_GT(sim_symbols("swarm-drone-sim"), 0) << "control: the simulated drones do link libsim";
  EXPECT_EQ(sim_symbols("swarm-positioning"), 0);
  EXPECT_EQ(sim_symbols("swarm-formation"), 0);
  EXPECT_EQ(sim_symbols("swarm-drone"), 0) << "the drone agent for an aircraft ships no simulator";
}

TEST(Firewall, SwarmctlRunGivesTheServicesTheMissionWithoutTheTruth) {
  // The services' scenario file: what swarmctl run writes for them and passes on their command line.
  Harness h;
  const std::string dir = std::filesystem::path(h.log("x")).parent_path().string();
  auto& run = h.start("swarmctl-run", {"swarmctl", "run", kScenarios + "cumcm-q1-3.textproto", "--json", "--domain", std::to_string(h.domain()),
                                       "--log-dir", dir});
  ASSERT_EQ(Harness::wait_exit(run, 90s), std::optional<int>(0)) << h.read("swarmctl-run");
  std::ifstream in(dir + "/mission.textproto");
  ASSERT_TRUE(in) << "no mission file for the services";
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("formation {"), std::string::npos);
  EXPECT_EQ(text.find("simulation {"), std::string::npos) << "the simulation part is truth";
  EXPECT_EQ(text.find("initial {"), std::string::npos) << "the initial positions (Table 1) are truth";
  EXPECT_EQ(text.find("rho_m"), std::string::npos);
  EXPECT_EQ(text.find("seed:"), std::string::npos);
  // Control: the whole scenario (what the simulated drones read) has them.
  std::ifstream whole(kScenarios + "cumcm-q1-3.textproto");
  const std::string all((std::istreambuf_iterator<char>(whole)), std::istreambuf_iterator<char>());
  EXPECT_NE(all.find("rho_m"), std::string::npos);
}

TEST(Firewall, PositioningAndFormationDoNotSubscribeToSimTopics) {
  Harness h;
  dds::ParticipantOptions po;
  po.domain = h.domain();
  po.name = "firewall probe";
  dds::Participant probe(po);
  auto truth = probe.writer(dds::kGroundTruth);
  auto emission = probe.writer(dds::kEmission);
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
  EXPECT_EQ(emission.matched(), 0);
  // Control: a simulated drone does read the simulated signals (its sensor measures the emitters'
  // true poses), and still not the others' per-step truth.
  h.drone("cumcm-q1-3.textproto", 4);
  EXPECT_TRUE(wait_for([&] { return emission.matched() == 1; }, 10s));
  EXPECT_EQ(truth.matched(), 0);
}

}  // namespace
}  // namespace swarm::test
