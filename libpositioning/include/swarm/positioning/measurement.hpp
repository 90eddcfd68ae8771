#pragma once
// What a receiver measures and what it believes about the emitters.
// Frame: the formation frame (seed §2.1.1): origin FY00, +x towards FY01, +y 90° counter-clockwise;
// metres and radians throughout.

#include <Eigen/Core>

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace swarm::positioning {

using Vec2 = Eigen::Vector2d;
using EmitterId = int;  // drone number: FY00 is 0, FY07 is 7

// A drone that emits this round, at the position the receiver believes it has.
struct Emitter {
  EmitterId id = 0;
  Vec2 position = Vec2::Zero();
};

// Where a signal came from: a known emitter number, or the name of an anonymous signal ("s1")
// whose emitter number the receiver does not know.
using SourceRef = std::variant<EmitterId, std::string>;

// Measurement form (a): the unsigned angle in (0, π) between the lines from the receiver to two
// emitters (the contest's measurement).
struct PairAngle {
  SourceRef a;
  SourceRef b;
  double rad = 0.0;
};

// Measurement form (b): the bearing of an emitter in the receiver's body frame, counter-clockwise
// from the body x axis; the receiver's heading in the formation frame is unknown.
struct Bearing {
  SourceRef emitter;
  double rad = 0.0;
};

enum class MeasurementModel { pair_angles, bearings };

// The receiver's belief about where it is (its own nominal slot). It resolves mirror ambiguities and
// rules out emitter assignments whose fix lies farther than radius_m from it.
struct Prior {
  Vec2 position = Vec2::Zero();
  double radius_m = 20.0;
};

}  // namespace swarm::positioning
