// A drone process names its drones in its participant's user data (swarm-drone ids=…), and the
// formation reads them back from discovery: the list must round-trip, and stay short (a participant
// name over 255 characters is never discovered with Fast DDS 2.9.1; service_main.hpp).
#include "swarm/dds/service_main.hpp"

#include <gtest/gtest.h>

#include <numeric>

namespace swarm::dds {
namespace {

TEST(IdList, RunsBecomeRangesAndReadBack) {
  EXPECT_EQ(format_id_list({0, 1, 2, 3}), "0-3");
  EXPECT_EQ(format_id_list({7}), "7");
  EXPECT_EQ(format_id_list({5, 1, 2, 9, 3, 10, 12}), "1-3,5,9-10,12");
  EXPECT_EQ(format_id_list({4, 4, 5}), "4-5") << "duplicates once";
  const std::vector<int> ids{0, 1, 2, 40, 41, 99, 500, 501, 502, 503};
  EXPECT_EQ(parse_id_list(format_id_list(ids)), ids);
}

TEST(IdList, AHundredDronesFitInAFewBytes) {
  std::vector<int> ids(100);
  std::iota(ids.begin(), ids.end(), 900);
  const std::string text = format_id_list(ids);
  EXPECT_EQ(text, "900-999");
  EXPECT_EQ(drone_ids("swarm-drone ids=" + text), ids);
}

TEST(IdList, UserDataThatIsNotADroneListNamesNoDrones) {
  EXPECT_TRUE(drone_ids("swarm-positioning").empty());
  EXPECT_TRUE(drone_ids("swarm-drone ids=3-1").empty());
  EXPECT_TRUE(drone_ids("swarm-drone ids=a").empty());
}

}  // namespace
}  // namespace swarm::dds
