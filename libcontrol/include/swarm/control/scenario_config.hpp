#pragma once
// The control side of a scenario: its mission (the formation, the emitter policy, the controller and
// its gains, the stop criteria, the sensor's stated noise). Every function takes a scenario::Mission,
// a type without the simulation's truth (initial positions, seed, disturbances).

#include "swarm/control/adjustment.hpp"
#include "swarm/control/flight_controller.hpp"
#include "swarm/control/formation.hpp"
#include "swarm/scenario/scenario.pb.h"
#include "swarm/scenario/scenario_file.hpp"

#include <optional>
#include <string>

#include <vector>

namespace swarm::control {

// What the schema check (scenario::load_scenario) cannot know, the control side checks: the emitter
// policy is a registered one and, for a flight, one that flies. `file` names the scenario in the
// error.
std::optional<scenario::LoadError> check_mission(const scenario::Mission& m, const std::string& file);
// scenario::load_scenario, parse_scenario and load_mission, then check_mission: what every command
// and service loads with (the services load the mission only).
std::optional<scenario::LoadError> load_checked_scenario(const std::string& path, scenario::Scenario& out);
std::optional<scenario::LoadError> parse_checked_scenario(const std::string& text, const std::string& name, scenario::Scenario& out);
std::optional<scenario::LoadError> load_checked_mission(const std::string& path, scenario::Mission& out);

Formation formation_from_spec(const scenario::Formation& spec);
positioning::MeasurementModel measurement_model(const scenario::Mission& m);
AdjustmentConfig adjustment_config(const scenario::Mission& m);
// The scenario's integrity block, the alert limit resolved against the formation's spacing.
positioning::IntegrityParams integrity_params(const scenario::Mission& m);
// The frame's references: the scenario's trusted_reference, or the formation's origin and axis drones.
std::vector<int> trusted_references(const scenario::Mission& m, const Formation& formation);
// Flying scenarios: the PID gains and error weights of seed eqs. (22)-(26), and whether to correct.
FlightGains flight_gains(const scenario::Mission& m);

}  // namespace swarm::control
