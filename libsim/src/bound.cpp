#include "swarm/sim/bound.hpp"

#include "swarm/positioning/network.hpp"

#include <algorithm>
#include <cmath>

namespace swarm::sim {

MissionBound mission_bound(const MissionResult& m, positioning::MeasurementModel model, double sigma_rad, const std::vector<int>& trusted,
                           int snapshots) {
  MissionBound out;
  if (sigma_rad <= 0.0 || m.rounds.size() < 2) return out;
  // Round r measured the geometry left by round r - 1; the bound is on the positions at the last
  // measurement (the last move is known exactly, so the final positions have the same bound).
  const std::map<int, Eigen::Vector2d>& last = m.rounds[m.rounds.size() - 2].positions;
  positioning::NetworkProblem net;
  net.model = model;
  net.sigma_rad = sigma_rad;
  std::map<int, int> node;
  std::vector<int> ids;
  for (const auto& [id, p] : last) {
    node[id] = static_cast<int>(ids.size());
    ids.push_back(id);
    net.nodes.push_back(p);
    net.anchored.push_back(std::find(trusted.begin(), trusted.end(), id) != trusted.end());
  }
  for (std::size_t r = 1; r < m.rounds.size(); ++r) {
    const std::vector<int>& emitters = m.rounds[r].emitters;
    const std::map<int, Eigen::Vector2d>& then = m.rounds[r - 1].positions;
    if (emitters.size() < 2) continue;
    ++out.rounds;
    for (const auto& [id, p] : then) {
      if (!node.count(id) || std::find(emitters.begin(), emitters.end(), id) != emitters.end()) continue;
      positioning::NetworkObservation ob;
      ob.receiver = node.at(id);
      ob.receiver_offset = p - last.at(id);
      bool known = true;
      for (int e : emitters) {
        if (!node.count(e) || !then.count(e)) {
          known = false;
          break;
        }
        ob.emitters.push_back(node.at(e));
        ob.emitter_offsets.push_back(then.at(e) - last.at(e));
      }
      if (!known) continue;
      const int k = static_cast<int>(emitters.size());
      for (int s = 0; s < snapshots; ++s) {
        if (model == positioning::MeasurementModel::bearings) {
          for (int e = 0; e < k; ++e) ob.bearings.push_back({e, 0.0});
        } else {
          for (int a = 0; a < k; ++a)
            for (int b = a + 1; b < k; ++b) ob.angles.push_back({a, b, 0.0});
        }
      }
      // Bearings: one heading per snapshot would be exact; one per round is what the estimator solves
      // (a receiver's heading is constant while it hovers), so the bound uses the same.
      net.observations.push_back(std::move(ob));
    }
  }
  const auto bound = positioning::network_crlb(net);
  if (!bound) return out;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (net.anchored[i] || !bound->determined[i]) continue;
    const double rmse = std::sqrt(bound->covariance[i].trace());
    out.rmse_m[ids[i]] = rmse;
    out.max_m = std::max(out.max_m, rmse);
  }
  return out;
}

MissionBound mission_bound(const scenario::Scenario& s, const MissionResult& mission, const MissionOverrides& overrides) {
  std::vector<int> trusted;
  for (int id : s.trusted_reference()) trusted.push_back(id);
  if (trusted.empty()) {
    trusted.push_back(mission.formation.origin_id());
    trusted.push_back(mission.formation.axis_id());
  }
  const SensorModel sensing = sensor_model(s, overrides);
  return mission_bound(mission, sensing.model, sensing.sigma_rad, trusted, sensing.snapshots);
}

}  // namespace swarm::sim
