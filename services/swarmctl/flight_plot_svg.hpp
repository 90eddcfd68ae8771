#pragma once
// The picture of a flying mission (`swarmctl simulate --plot` on a flying scenario): the true ground
// tracks of the PID run (the leader's with its manoeuvres marked), and the RMS formation error over
// time with PID correction and without, on a log scale, with the manoeuvres and the settling
// threshold drawn in.

#include "swarm/sim/flight.hpp"

#include <string>

namespace swarm::cli {

std::string render_flight_svg(const sim::FlightResult& pid, const sim::FlightResult& none, int leader, const std::string& title);

}  // namespace swarm::cli
