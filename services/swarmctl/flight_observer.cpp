#include "flight_observer.hpp"

#include "swarm/control/scenario_config.hpp"

#include <algorithm>
#include <iterator>

namespace swarm::cli {

FlightObserver::FlightObserver(const scenario::Scenario& s) : scenario_(s), formation_(control::formation_from_spec(s.mission().formation())) {}

void FlightObserver::on_truth(const msg::GroundTruth& g) {
  if (g.emitting() || g.step() == 0) return;  // signals, and the poses before the flight
  poses_[static_cast<int>(g.step())][g.drone()] = {Eigen::Vector3d(g.x(), g.y(), g.z()), g.yaw()};
}

void FlightObserver::on_status(const msg::FormationStatus& st) {
  phase_ = st.phase();
  rounds_ = static_cast<int>(st.round());
  emissions_ = static_cast<int>(st.emissions_total());
  lost_.clear();
  for (const auto& d : st.drones())
    if (d.state() == msg::DRONE_LOST) lost_.insert(d.drone());
  ever_lost_.insert(lost_.begin(), lost_.end());
}

std::set<int> FlightObserver::back() const {
  std::set<int> out;
  std::set_difference(ever_lost_.begin(), ever_lost_.end(), lost_.begin(), lost_.end(), std::inserter(out, out.end()));
  return out;
}

int FlightObserver::poses_missing() const {
  int missing = 0;
  for (const auto& [step, drones] : poses_)
    for (int id : formation_.ids())
      if (!ever_lost_.count(id) && !drones.count(id)) ++missing;
  return missing;
}

sim::FlightResult FlightObserver::result() const {
  sim::FlightResult r;
  r.scenario = scenario_.mission().name();
  r.correction = true;
  sim::FlightScorer scorer(formation_, scenario_.mission().flight_plan());
  const int leader = formation_.origin_id();
  for (const auto& [step, drones] : poses_) {
    const auto l = drones.find(leader);
    if (l == drones.end()) continue;
    std::map<int, Eigen::Vector3d> positions;
    for (const auto& [id, p] : drones) positions[id] = p.position;
    scorer.add(step - 1, positions, l->second.yaw);  // the pose at the start of `step` is the one after step - 1
  }
  scorer.finish(r);
  r.emissions_total = emissions_;
  return r;
}

}  // namespace swarm::cli
