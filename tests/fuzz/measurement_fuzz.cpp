// libFuzzer: arbitrary bytes as a received swarm/bearing_measurement sample (CDR, as the wire
// delivers it), through positioning's check and, when accepted, the cooperative estimator.
#include "measurement_check.hpp"
#include "swarm/control/estimator.hpp"
#include "swarm/control/formation.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/msg/swarm.h"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace swarm;

// The Q1(3) circle: FY00 at the centre, FY01..FY09 on 100 m.
const control::Formation& formation() {
  static const control::Formation f = control::Formation::circle(100, 9);
  return f;
}

}  // namespace

// SWARM_FUZZ_SEED_DIR: write valid samples there first (pair angles and bearings, as drones send).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("SWARM_FUZZ_SEED_DIR");
  if (!dir) return 0;
  for (int kind = 0; kind < 4; ++kind) {  // pair angles and bearings, each in a round of either parity
    msg::BearingMeasurement m;
    m.receiver(5);
    m.round(static_cast<std::uint32_t>(3 + kind / 2));
    m.sigma_rad(1.7e-3);
    for (std::uint32_t s = 0; s < 4; ++s) {
      if (kind % 2 == 0) {
        msg::SignalPairAngle a;
        a.signal_a(s);
        a.signal_b((s + 1) % 4);
        a.rad(0.3 + 0.2 * s);
        m.angles().push_back(a);
      } else {
        msg::SignalBearing b;
        b.signal(s);
        b.rad(-1.0 + 0.6 * s);
        m.bearings().push_back(b);
      }
    }
    std::vector<char> bytes(msg::BearingMeasurement::getCdrSerializedSize(m) + 4);
    eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.serialize_encapsulation();
    m.serialize(cdr);
    std::ofstream(std::string(dir) + "/seed-" + std::to_string(kind) + ".cdr", std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(cdr.getSerializedDataLength()));
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 1 << 16) return 0;
  // What BearingMeasurementPubSubType::deserialize does with a received payload (without the
  // participant headers, which clang's C++20 cannot compile next to fastcdr's).
  std::vector<char> bytes(data, data + size);
  eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  msg::BearingMeasurement m;
  try {
    cdr.read_encapsulation();
    m.deserialize(cdr);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return 0;  // the wire refuses it before the service sees it
  }

  // One model per input, by the round's parity (half the cost of trying both: the fuzzer still
  // reaches both, and the seeds hold both parities).
  {
    const auto model = m.round() % 2 == 0 ? positioning::MeasurementModel::pair_angles : positioning::MeasurementModel::bearings;
    positioning_service::MeasurementContext context;
    if (positioning_service::check_measurement(m, formation(), model, context)) return 0;  // refused, with a reason
    // Accepted: what the service hands the estimator, every signal taken as the drone of its number.
    control::AdjustmentConfig config;
    config.model = model;
    config.estimation = control::Estimation::cooperative;
    control::SwarmEstimator estimator(formation(), config);
    control::SwarmBelief beliefs;
    for (const auto& slot : formation().slots()) {
      control::DroneBelief b;
      b.position = slot.position;
      b.trusted = slot.id <= 1;
      beliefs[slot.id] = b;
    }
    control::RoundMeasurements round;
    round.round = static_cast<int>(m.round() % 1000000);
    for (int id = 0; id <= 3; ++id) round.emitters.push_back(id);
    control::ReceiverMeasurement r;
    r.receiver = m.receiver();
    auto source = [](std::uint32_t signal) -> positioning::SourceRef { return static_cast<int>(signal % 10); };
    for (const auto& b : m.bearings()) r.bearings.push_back({source(b.signal()), b.rad()});
    for (const auto& a : m.angles()) r.angles.push_back({source(a.signal_a()), source(a.signal_b()), a.rad()});
    round.receivers.push_back(r);
    (void)estimator.estimate(round, beliefs);
  }
  return 0;
}
