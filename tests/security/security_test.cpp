// DDS Security: a mission with every participant authenticated (PKI-DH), its permissions
// checked (Access-Permissions) and its topics encrypted (AES-GCM-GMAC), with the PKI of
// deploy/security/make-pki.sh; and what an outsider, a foreign or expired certificate, a drone
// reaching beyond its role and a drone claiming another's measurements get.
#include "mission_harness.hpp"

#include <fmt/format.h>

#include <regex>

namespace swarm::test {
namespace {

using namespace std::chrono_literals;

const std::string kMakePki = std::string(SWARM_SOURCE_DIR) + "/deploy/security/make-pki.sh";

// SWARM_SECURITY_DIR for this test process's own participants, restored after.
class Secure : public ::testing::Test {
 protected:
  void use(const std::string& dir) { ::setenv("SWARM_SECURITY_DIR", dir.c_str(), 1); }
  void TearDown() override { ::unsetenv("SWARM_SECURITY_DIR"); }
};

// The services of a secure mission, each with its own identity from `pki`.
cli::ChildProcess& start_secure_mission(Harness& h, const std::string& pki, const std::string& sc, std::vector<std::string> formation_args) {
  const std::map<std::string, std::string> env{{"SWARM_SECURITY_DIR", pki}};
  h.start("swarm-positioning", {"swarm-positioning", "--scenario", kScenarios + sc}, "", env);
  std::vector<std::string> f{"swarm-formation", "--scenario", kScenarios + sc};
  f.insert(f.end(), formation_args.begin(), formation_args.end());
  auto& formation = h.start("swarm-formation", f, "", env);
  for (int id = 0; id <= 9; ++id)
    h.start("swarm-drone-" + std::to_string(id), {"swarm-drone-sim", "--scenario", kScenarios + sc, "--id", std::to_string(id)}, "", env);
  return formation;
}

// A participant with drone 3's credentials (its identity and partition), in this test process.
std::unique_ptr<dds::Participant> as_drone_3(Harness& h, const std::string& name) {
  dds::ParticipantOptions po;
  po.domain = h.domain();
  po.name = name;
  po.identity = "drone-3";
  po.partitions = {"drone-3"};
  return std::make_unique<dds::Participant>(po);
}

TEST_F(Secure, ASecureMissionGivesThePlainMissionsRoundsAndFinalError) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto", run_out = h.log("run-stdout"), sim_out = h.log("simulate-stdout");
  auto& run = h.start("swarmctl-run", {"swarmctl", "run", kScenarios + sc, "--secure", "--json", "--domain", std::to_string(h.domain()), "--log-dir",
                                       std::filesystem::path(h.log("x")).parent_path().string()},
                      run_out);
  ASSERT_EQ(Harness::wait_exit(run, 90s), std::optional<int>(0)) << h.read("swarmctl-run");
  auto& simulate = h.start("swarmctl-simulate", {"swarmctl", "simulate", kScenarios + sc, "--json"}, sim_out);
  ASSERT_EQ(Harness::wait_exit(simulate, 30s), std::optional<int>(0));
  const auto secure = json_lines(run_out), offline = json_lines(sim_out);
  ASSERT_FALSE(secure.empty());
  ASSERT_EQ(secure.size(), offline.size()) << "the same number of rounds";
  for (std::size_t k = 0; k + 1 < secure.size(); ++k) {
    EXPECT_EQ(secure[k]["emitters"], offline[k]["emitters"]) << "round " << k;
    EXPECT_NEAR(secure[k]["max_slot_error_m"].get<double>(), offline[k]["max_slot_error_m"].get<double>(), 1e-9) << "round " << k;
  }
  EXPECT_TRUE(secure.back()["summary"]["converged"].get<bool>());
  // Every participant was secure: the services' logs name no plain participant, and no handshake failed.
  for (const char* service : {"swarm-positioning", "swarm-formation"}) EXPECT_EQ(h.read(service).find("authentication_failed"), std::string::npos);
}

// The cone's drones are 1..15: run --secure makes an identity per process it starts (drone-1-5,
// drone-6-10, drone-11-15), not make-pki.sh's groups from 0 (drone-0-4 …, whose drone-1-5 was
// missing: the processes could not authenticate).
TEST_F(Secure, RunSecureGivesEachDroneProcessOfAFormationNotFromZeroItsIdentity) {
  Harness h;
  const std::string logs = std::filesystem::path(h.log("x")).parent_path().string(), run_out = h.log("run-stdout");
  auto& run = h.start("swarmctl-run", {"swarmctl", "run", kScenarios + "cumcm-q2-cone.textproto", "--secure", "--drones-per-process", "5", "--json",
                                       "--domain", std::to_string(h.domain()), "--log-dir", logs},
                      run_out);
  ASSERT_EQ(Harness::wait_exit(run, 90s), std::optional<int>(0)) << h.read("swarmctl-run");
  const auto rows = json_lines(run_out);
  ASSERT_FALSE(rows.empty());
  EXPECT_TRUE(rows.back()["summary"]["converged"].get<bool>());
  for (const char* identity : {"drone-1-5", "drone-6-10", "drone-11-15"})
    EXPECT_TRUE(std::filesystem::exists(logs + "/pki/" + identity + ".pem")) << identity;
  EXPECT_FALSE(std::filesystem::exists(logs + "/pki/drone-0-4.pem"));
}

TEST_F(Secure, WithoutCredentialsAParticipantSeesNothingAndReachesNoOne) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto", pki = make_pki(h, "pki");
  auto& formation = start_secure_mission(h, pki, sc, {"--round-period-ms", "1500"});
  // A plain participant on the same domain: the statuses of the running mission never reach it.
  auto& echo = h.start("echo", {"swarmctl", "echo", "swarm/formation_status", "--timeout", "5"}, h.log("echo-stdout"), {{"SWARM_SECURITY_DIR", ""}});
  // ... and its measurements reach no reader: its writer never matches.
  dds::ParticipantOptions po;
  po.domain = h.domain();
  po.name = "test outsider";
  dds::Participant outsider(po);
  auto writer = outsider.writer(dds::kBearingMeasurement);
  for (int k = 0; k < 30; ++k) {
    msg::BearingMeasurement m;
    m.receiver(5);
    m.round(1);
    writer.write(m);
    std::this_thread::sleep_for(100ms);
  }
  EXPECT_EQ(writer.matched(), 0) << "a secure reader matched a plain writer";
  EXPECT_EQ(Harness::wait_exit(echo, 20s), std::optional<int>(1)) << "no sample seen: exit 1; " << h.read("echo");
  EXPECT_EQ(h.read("echo-stdout").find("{\""), std::string::npos) << "a plain participant saw a status";
  ASSERT_EQ(Harness::wait_exit(formation, 60s), std::optional<int>(0)) << h.read("swarm-formation");
  h.stop_all();
  EXPECT_EQ(h.field("swarm-positioning", "stop", "rejected"), 0) << h.read("swarm-positioning");
}

TEST_F(Secure, ACertificateOfAnotherCaOrAnExpiredOneIsRefused) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto", pki = make_pki(h, "pki"), other = make_pki(h, "other-ca");
  // The mission's own CAs and documents, the observer's certificate expired a year ago.
  const std::string expired = std::filesystem::path(pki).parent_path() / "expired";
  std::filesystem::copy(pki, expired, std::filesystem::copy_options::recursive);
  const std::string cmd = fmt::format("'{}' --dir '{}' --drones 10 --identity observer --not-before 20240101000000Z --not-after 20250101000000Z > '{}' 2>&1",
                                      kMakePki, expired, h.log("make-pki-expired"));
  ASSERT_EQ(std::system(cmd.c_str()), 0) << h.read("make-pki-expired");
  auto& formation = start_secure_mission(h, pki, sc, {"--round-period-ms", "1500"});
  auto& foreign = h.start("echo-other-ca", {"swarmctl", "echo", "swarm/formation_status", "--timeout", "6"}, h.log("other-stdout"),
                          {{"SWARM_SECURITY_DIR", other}});
  auto& stale = h.start("echo-expired", {"swarmctl", "echo", "swarm/formation_status", "--timeout", "6"}, h.log("expired-stdout"),
                        {{"SWARM_SECURITY_DIR", expired}});
  const auto foreign_rc = Harness::wait_exit(foreign, 20s), stale_rc = Harness::wait_exit(stale, 20s);
  ASSERT_TRUE(foreign_rc && stale_rc);
  EXPECT_NE(*foreign_rc, 0) << h.read("echo-other-ca");
  EXPECT_NE(*stale_rc, 0) << h.read("echo-expired");
  // (Fast DDS prints its own errors on stdout: no JSON line is what matters.)
  EXPECT_EQ(h.read("other-stdout").find("{\""), std::string::npos) << "a certificate of another CA saw a status";
  EXPECT_EQ(h.read("expired-stdout").find("{\""), std::string::npos) << "an expired certificate saw a status";
  EXPECT_NE(h.read("echo-expired").find("cannot create a secure DDS participant 'observer'"), std::string::npos) << h.read("echo-expired");
  ASSERT_EQ(Harness::wait_exit(formation, 60s), std::optional<int>(0)) << h.read("swarm-formation");
  // The mission's side saw the foreign participant fail its handshake, in its own log.
  EXPECT_NE(h.read("swarm-formation").find("event=authentication_failed"), std::string::npos) << h.read("swarm-formation");
}

TEST_F(Secure, DroneCredentialsCannotWriteMotionCommands) {
  Harness h;
  use(make_pki(h, "pki"));
  const auto drone = as_drone_3(h, "test drone 3");
  EXPECT_NO_THROW(drone->writer(dds::kBearingMeasurement)) << "its own role";
  try {
    drone->writer(dds::kMotionCommands);
    ADD_FAILURE() << "a drone created a swarm/motion_commands writer";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("permissions of 'drone-3' do not allow writing swarm/motion_commands"), std::string::npos) << e.what();
  }
}

// A PKI for real drones (make-pki.sh --hardware) grants nobody the simulator's topics: a drone
// cannot publish "truth", which a simulated drone's identity may.
TEST_F(Secure, WithAHardwarePkiADroneCannotWriteTheSimulatorsTruth) {
  Harness h;
  use(make_pki(h, "sim-pki"));
  EXPECT_NO_THROW(as_drone_3(h, "simulated drone 3")->writer(dds::kGroundTruth)) << "a simulated drone publishes its pose";
  use(make_pki(h, "hardware-pki", "--hardware"));
  const auto drone = as_drone_3(h, "real drone 3");
  EXPECT_NO_THROW(drone->writer(dds::kBearingMeasurement));
  try {
    drone->writer(dds::kGroundTruth);
    ADD_FAILURE() << "a drone of a hardware PKI created a sim/ground_truth writer";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("permissions of 'drone-3' do not allow writing sim/ground_truth"), std::string::npos) << e.what();
  }
}

// The PKI grants domains 0..230 (the DDS Security range; Cyclone DDS 0.10 refuses documents past it):
// a secure participant past them is refused with that reason, not with Fast DDS's bare failure.
TEST_F(Secure, ADomainThePkiDoesNotGrantIsRefusedWithItsReason) {
  Harness h;
  use(make_pki(h, "pki"));
  dds::ParticipantOptions po;
  po.domain = 231;
  po.name = "test domain 231";
  po.identity = "observer";
  try {
    dds::Participant p(po);
    ADD_FAILURE() << "a secure participant was created on domain 231";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("domain 231 is outside 0..230"), std::string::npos) << e.what();
  }
}

TEST_F(Secure, AMeasurementClaimingAnotherDroneIsRejectedCountedAndTheMissionConverges) {
  Harness h;
  const std::string sc = "cumcm-q1-3.textproto", pki = make_pki(h, "pki");
  use(pki);
  auto& formation = start_secure_mission(h, pki, sc, {"--round-period-ms", "300"});
  // Drone 3's credentials (its own partition), claiming to be drone 5, every round.
  const auto impostor = as_drone_3(h, "test impostor");
  auto writer = impostor->writer(dds::kBearingMeasurement);
  const auto until = Clock::now() + 60s;
  std::optional<int> rc;
  for (int k = 0; Clock::now() < until && !(rc = formation.poll()); ++k) {
    msg::BearingMeasurement m;
    m.receiver(5);
    m.round(static_cast<std::uint32_t>(1 + k / 3));
    msg::SignalPairAngle a;
    a.signal_a(1);
    a.signal_b(2);
    a.rad(1.0);
    m.angles().push_back(a);
    m.sigma_rad(1e-3);
    writer.write(m);
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_EQ(rc, std::optional<int>(0)) << h.read("swarm-formation");
  h.stop_all();
  EXPECT_GT(h.field("swarm-positioning", "stop", "rejected_impersonation"), 0) << h.read("swarm-positioning");
  EXPECT_NE(h.read("swarm-positioning").find("reason=impersonation receiver=5"), std::string::npos);
}

}  // namespace
}  // namespace swarm::test
