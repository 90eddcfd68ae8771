// The Fast DDS profiles file must load, or the participant refuses to start: Fast DDS on its own logs
// a parse error and goes on with its defaults, and a restarted container whose network's DNS has no
// answer yet for `discovery-server` would then run isolated from the mission.
#include "swarm/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

namespace swarm::dds {
namespace {

using namespace std::chrono_literals;

// Profile names are unique within a process: each test's profile has its own.
std::string profile(const std::string& participant_name) {
  return R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <participant profile_name=")" + participant_name +
         R"(" is_default_profile="true"><rtps><name>)" + participant_name + R"(</name></rtps></participant>
</profiles></dds>
)";
}

// A discovery-server client, as deploy/fastdds/discovery-client.xml: its transport descriptor parses
// before the participant profile, which Fast DDS refuses whole when `server` does not resolve.
std::string client_profile(const std::string& name, const std::string& server) {
  return R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <transport_descriptors><transport_descriptor><transport_id>)" + name + R"(_udp</transport_id><type>UDPv4</type></transport_descriptor></transport_descriptors>
  <participant profile_name=")" + name + R"(" is_default_profile="true"><rtps><name>)" + name + R"(</name><builtin><discovery_config>
    <discoveryProtocol>CLIENT</discoveryProtocol>
    <discoveryServersList><RemoteServer prefix="44.53.00.5f.45.50.52.4f.53.49.4d.41"><metatrafficUnicastLocatorList>
      <locator><udpv4><address>)" + server + R"(</address><port>11811</port></udpv4></locator>
    </metatrafficUnicastLocatorList></RemoteServer></discoveryServersList>
  </discovery_config></builtin><userTransports><transport_id>)" + name + R"(_udp</transport_id></userTransports></rtps></participant>
</profiles></dds>
)";
}

std::string file(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + ".xml")).string();
}

TEST(Profiles, AProfilesFileThatLoadsGivesNewParticipantsItsDefaultProfile) {
  const std::string path = file("swarm-profile-good");
  std::ofstream(path) << profile("from-the-good-profile");
  EXPECT_TRUE(load_profiles_file(path, 0ms, 10ms));
  EXPECT_EQ(eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->get_default_participant_qos().name().to_string(),
            "from-the-good-profile");
  std::filesystem::remove(path);
}

TEST(Profiles, AFileThatNeverLoadsIsRefusedOnceThePatienceIsOver) {
  const std::string path = file("swarm-profile-bad");
  std::ofstream(path) << client_profile("never", "no-such-host.invalid");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(load_profiles_file(path, 600ms, 100ms));
  EXPECT_GE(std::chrono::steady_clock::now() - start, 500ms) << "tried again until the patience was over";
  std::filesystem::remove(path);
}

// What a restarted container sees: the name resolves a moment later. Fast DDS parses a file that
// failed again (it would otherwise have to be restarted), and the repaired profile is the default.
TEST(Profiles, AFileThatLoadsOnALaterAttemptIsTaken) {
  const std::string path = file("swarm-profile-late");
  std::ofstream(path) << client_profile("late", "no-such-host.invalid");
  std::thread repair([&] {
    std::this_thread::sleep_for(300ms);
    std::ofstream(path + ".tmp") << client_profile("late", "127.0.0.1");
    std::filesystem::rename(path + ".tmp", path);
  });
  const bool loaded = load_profiles_file(path, 5s, 100ms);
  repair.join();
  EXPECT_TRUE(loaded);
  EXPECT_EQ(eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->get_default_participant_qos().name().to_string(),
            "late");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace swarm::dds
