#pragma once
// The first thing a user hooks up before a real antenna array: its log. ReplayBearingSource feeds a
// drone agent the bearings (or pair angles) a sensor recorded, round by round, from JSON lines:
//   {"round":1,"bearings":[{"signal":1234,"rad":0.52},...],"sigma_rad":0.0017}
//   {"round":2,"angles":[{"signal_a":1234,"signal_b":99,"rad":1.2},...]}
// Signals are named by the ids the emitters' signals carried. A malformed line stops the load with
// the file, the line and what is wrong. StillAirframe flies nothing and emits nothing.

#include "hardware.hpp"

#include <map>
#include <memory>
#include <string>

namespace swarm::drone {

class ReplayBearingSource : public BearingSource {
 public:
  // Throws std::runtime_error naming the file and line of the first bad record.
  static ReplayBearingSource load(const std::string& path);
  static ReplayBearingSource parse(std::istream& in, const std::string& name);

  [[nodiscard]] std::vector<std::uint32_t> heard(int round) const override;
  control::ReceiverMeasurement measure(int round) override;
  [[nodiscard]] double sigma_rad() const override { return sigma_rad_; }
  [[nodiscard]] std::size_t rounds() const { return rounds_.size(); }

 private:
  std::map<int, control::ReceiverMeasurement> rounds_;
  double sigma_rad_ = 0.0;
};

class StillAirframe : public Airframe {
 public:
  positioning::Vec2 move_by(int, const positioning::Vec2&) override { return positioning::Vec2::Zero(); }
  [[nodiscard]] positioning::Vec2 odometry() const override { return positioning::Vec2::Zero(); }
  void transmit(int, int, std::uint32_t) override {}
  void fly(int, double, double) override {}
  void fly_plan(int) override {}
  [[nodiscard]] Imu imu() override { return {}; }
  [[nodiscard]] std::optional<Track> track(int, const Imu&) const override { return std::nullopt; }
};

}  // namespace swarm::drone
