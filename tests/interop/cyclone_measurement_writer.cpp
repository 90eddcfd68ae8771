// A second vendor feeding positioning: Cyclone DDS, built from the same swarm.idl by idlc, publishes
// the swarm/bearing_measurement messages of an MCAP recording (in the order they were produced).
// Each message is decoded with the schema stored in the file (librecording's IDL reader, as JSON:
// no Fast DDS code here) into idlc's struct and written with dds_write, with the topic's QoS, once
// a reader has matched; then it waits for them to be acknowledged.
//
//   cyclone_measurement_writer FILE.mcap --domain D [--match-timeout S]
// Prints "matched" when the first reader matched, then "published N"; exit 0 when every sample was
// acknowledged, 1 when no reader matched or acknowledgements are missing, 2 on a bad file or DDS
// error. Discovery is whatever CYCLONEDDS_URI says (the tests use deploy/cyclonedds/loopback.xml).

#include "cyclone_qos.hpp"
#include "swarm.h"
#include "swarm/recording/cdr_json.hpp"
#include "swarm/recording/idl_schema.hpp"
#include "swarm/recording/mcap_reader.hpp"
#include "swarm/recording/production_order.hpp"

#include <dds/dds.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

namespace {

// The IDL struct from the recorded sample's fields (decoded from its CDR as JSON).
struct Measurement {
  swarm_msg_BearingMeasurement sample{};
  std::vector<swarm_msg_SignalBearing> bearings;
  std::vector<swarm_msg_SignalPairAngle> angles;

  Measurement(const Measurement&) = delete;  // the sample points into the vectors
  explicit Measurement(const nlohmann::ordered_json& j) {
    // JSON has no NaN: a null double was one.
    auto num = [](const nlohmann::ordered_json& v) { return v.is_null() ? std::nan("") : v.get<double>(); };
    for (const auto& b : j["bearings"]) bearings.push_back({b["signal"].get<uint32_t>(), num(b["rad"])});
    for (const auto& a : j["angles"]) angles.push_back({a["signal_a"].get<uint32_t>(), a["signal_b"].get<uint32_t>(), num(a["rad"])});
    sample.receiver = j["receiver"].get<int32_t>();
    sample.round = j["round"].get<uint32_t>();
    sample.bearings = {static_cast<uint32_t>(bearings.size()), static_cast<uint32_t>(bearings.size()), bearings.data(), false};
    sample.angles = {static_cast<uint32_t>(angles.size()), static_cast<uint32_t>(angles.size()), angles.data(), false};
    sample.sigma_rad = num(j["sigma_rad"]);
    sample.odometry = {num(j["odometry"]["x"]), num(j["odometry"]["y"])};
    sample.stamp_ns = j["stamp_ns"].get<int64_t>();
  }
};

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  int domain = -1;
  double match_timeout_s = 20;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--domain" && k + 1 < argc) domain = std::atoi(argv[++k]);
    else if (a == "--match-timeout" && k + 1 < argc) match_timeout_s = std::atof(argv[++k]);
    else path = a;
  }
  if (path.empty() || domain < 0 || domain > 232) {
    std::cerr << "usage: cyclone_measurement_writer FILE.mcap --domain D [--match-timeout S]\n";
    return 2;
  }
  std::vector<nlohmann::ordered_json> measurements;
  try {
    const swarm::recording::McapReader reader(path);
    const auto* channel = reader.channel("swarm/bearing_measurement");
    if (!channel) throw std::runtime_error(path + " has no swarm/bearing_measurement");
    const auto& schema = reader.schemas().at(channel->schema_id);
    const auto idl = swarm::recording::idl::Schema::parse(schema.data);
    const auto* type = idl.find(schema.name);
    if (!type) throw std::runtime_error("the schema does not define " + schema.name);
    swarm::recording::ProductionOrder order(reader.statistics().message_start_time, 5'000'000'000);
    swarm::recording::DueMessage m;
    reader.read({.topics = {"swarm/bearing_measurement"}}, [&](const swarm::recording::Message& msg) {
      order.push(msg);
      while (order.pop(m)) measurements.push_back(swarm::recording::cdr_to_json(*type, m.data));
    });
    while (order.pop(m, true)) measurements.push_back(swarm::recording::cdr_to_json(*type, m.data));
  } catch (const std::exception& e) {
    std::cerr << "cyclone_measurement_writer: " << e.what() << "\n";
    return 2;
  }

  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant < 0) {
    std::cerr << "cyclone_measurement_writer: " << dds_strretcode(participant) << "\n";
    return 2;
  }
  const dds_entity_t topic = dds_create_topic(participant, &swarm_msg_BearingMeasurement_desc, "swarm/bearing_measurement", nullptr, nullptr);
  const auto qos = swarm::interop::topic_qos(4, true);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos.get(), nullptr);
  if (topic < 0 || writer < 0) {
    std::cerr << "cyclone_measurement_writer: cannot create the writer: " << dds_strretcode(writer < 0 ? writer : topic) << "\n";
    dds_delete(participant);
    return 2;
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(match_timeout_s * 1000));
  dds_publication_matched_status_t matched{};
  while (std::chrono::steady_clock::now() < until) {
    dds_get_publication_matched_status(writer, &matched);
    if (matched.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (matched.current_count == 0) {
    std::cerr << "cyclone_measurement_writer: no reader of swarm/bearing_measurement within " << match_timeout_s << " s\n";
    dds_delete(participant);
    return 1;
  }
  std::cout << "matched" << std::endl;
  // The reader has matched us too once it acknowledges: a small settle before the samples.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  long published = 0;
  for (const auto& j : measurements) {
    const Measurement m(j);
    if (const dds_return_t rc = dds_write(writer, &m.sample); rc != DDS_RETCODE_OK) {
      std::cerr << "cyclone_measurement_writer: write failed: " << dds_strretcode(rc) << "\n";
      dds_delete(participant);
      return 2;
    }
    ++published;
  }
  std::cout << "published " << published << std::endl;
  const dds_return_t acked = dds_wait_for_acks(writer, DDS_SECS(10));
  dds_delete(participant);
  if (acked != DDS_RETCODE_OK) {
    std::cerr << "cyclone_measurement_writer: not every sample acknowledged: " << dds_strretcode(acked) << "\n";
    return 1;
  }
  return 0;
}
