#include "swarm/sim/bound.hpp"

#include "swarm/control/information.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/positioning/network.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace swarm::sim {

namespace {

bool emitting(const std::vector<int>& emitters, int id) { return std::find(emitters.begin(), emitters.end(), id) != emitters.end(); }

// A problem whose nodes stand at `positions` (id order), the trusted ones anchored; the node of each id.
std::map<int, int> add_nodes(positioning::NetworkProblem& net, const std::map<int, Eigen::Vector2d>& positions, const std::vector<int>& trusted) {
  std::map<int, int> node;
  for (const auto& [id, p] : positions) {
    node[id] = static_cast<int>(net.nodes.size());
    net.nodes.push_back(p);
    net.anchored.push_back(std::find(trusted.begin(), trusted.end(), id) != trusted.end());
  }
  return node;
}

// One round's observations: every drone of `geometry` not emitting hears all the emitters
// (`snapshots` times); offsets from `node_at` (the positions the problem's nodes stand for).
bool add_round(positioning::NetworkProblem& net, const std::map<int, int>& node, const std::vector<int>& emitters,
               const std::map<int, Eigen::Vector2d>& geometry, const std::map<int, Eigen::Vector2d>& node_at, int snapshots) {
  const int k = static_cast<int>(emitters.size());
  bool any = false;
  for (const auto& [id, p] : geometry) {
    if (!node.count(id) || emitting(emitters, id)) continue;
    positioning::NetworkObservation ob;
    ob.receiver = node.at(id);
    ob.receiver_offset = p - node_at.at(id);
    bool known = true;
    for (int e : emitters) {
      if (!node.count(e) || !geometry.count(e)) {
        known = false;
        break;
      }
      ob.emitters.push_back(node.at(e));
      ob.emitter_offsets.push_back(geometry.at(e) - node_at.at(e));
    }
    if (!known) continue;
    for (int s = 0; s < snapshots; ++s) {
      if (net.model == positioning::MeasurementModel::bearings) {
        for (int e = 0; e < k; ++e) ob.bearings.push_back({e, 0.0});
      } else {
        for (int a = 0; a < k; ++a)
          for (int b = a + 1; b < k; ++b) ob.angles.push_back({a, b, 0.0});
      }
    }
    // Bearings: one heading per snapshot would be exact; one per round is what the estimator solves
    // (a receiver's heading is constant while it hovers), so the bound uses the same.
    net.observations.push_back(std::move(ob));
    any = true;
  }
  return any;
}

MissionBound drifting_bound(const MissionResult& m, positioning::MeasurementModel model, double sigma_rad, const std::vector<int>& trusted,
                            int snapshots, double drift_m) {
  MissionBound out;
  control::InformationHistory info;  // Σ of the rounds' (rad²) information, drift added between them
  int last_measured = 0;
  for (std::size_t r = 1; r < m.rounds.size(); ++r) {
    const RoundRecord& rec = m.rounds[r];
    if (rec.emitters.size() < 2 || rec.measured_at.empty()) continue;
    positioning::NetworkProblem net;
    net.model = model;
    net.sigma_rad = sigma_rad;
    const std::map<int, int> node = add_nodes(net, rec.measured_at, trusted);
    std::vector<int> ids;
    for (const auto& [id, k] : node) ids.push_back(id);
    if (!add_round(net, node, rec.emitters, rec.measured_at, rec.measured_at, snapshots)) continue;
    const auto lin = positioning::linearize_network(net);
    if (!lin) return {};
    if (last_measured > 0) info.add_drift(drift_m * drift_m * (rec.round - last_measured), sigma_rad);
    info.add(*lin, ids);
    last_measured = rec.round;
    ++out.rounds;
  }
  const std::vector<int> free = info.drones();  // untrusted drones, in id order
  if (free.empty()) return out;
  std::map<int, int> node;
  for (int id : free) node[id] = static_cast<int>(node.size());
  const positioning::InformationPrior p = info.to_prior(node, free.size());
  const int n = 2 * static_cast<int>(free.size());
  Eigen::MatrixXd lambda = Eigen::MatrixXd::Zero(n, n);
  for (const auto& b : p.blocks) lambda.block<2, 2>(2 * b.row, 2 * b.col) = b.value;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(lambda);
  if (eig.eigenvalues().minCoeff() <= 1e-12 * eig.eigenvalues().maxCoeff()) return out;  // a drone the rounds leave free
  const Eigen::MatrixXd cov = sigma_rad * sigma_rad * eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
  const int trailing = m.rounds.back().round - last_measured;  // periods of drift after the last measurement
  for (std::size_t i = 0; i < free.size(); ++i) {
    const int a = 2 * static_cast<int>(i);
    const double rmse = std::sqrt(cov(a, a) + cov(a + 1, a + 1) + 2.0 * drift_m * drift_m * trailing);
    out.rmse_m[free[i]] = rmse;
    out.max_m = std::max(out.max_m, rmse);
  }
  return out;
}

}  // namespace

MissionBound mission_bound(const MissionResult& m, positioning::MeasurementModel model, double sigma_rad, const std::vector<int>& trusted,
                           int snapshots, double drift_m) {
  MissionBound out;
  if (sigma_rad <= 0.0 || m.rounds.size() < 2) return out;
  if (drift_m > 0.0) return drifting_bound(m, model, sigma_rad, trusted, snapshots, drift_m);
  // Round r measured the geometry left by round r - 1; the bound is on the positions at the last
  // measurement (the last move is known exactly, so the final positions have the same bound).
  const std::map<int, Eigen::Vector2d>& last = m.rounds[m.rounds.size() - 2].positions;
  positioning::NetworkProblem net;
  net.model = model;
  net.sigma_rad = sigma_rad;
  const std::map<int, int> node = add_nodes(net, last, trusted);
  for (std::size_t r = 1; r < m.rounds.size(); ++r) {
    if (m.rounds[r].emitters.size() < 2) continue;
    add_round(net, node, m.rounds[r].emitters, m.rounds[r - 1].positions, last, snapshots);
    ++out.rounds;
  }
  const auto bound = positioning::network_crlb(net);
  if (!bound) return out;
  for (const auto& [id, i] : node) {
    if (net.anchored[i] || !bound->determined[i]) continue;
    const double rmse = std::sqrt(bound->covariance[i].trace());
    out.rmse_m[id] = rmse;
    out.max_m = std::max(out.max_m, rmse);
  }
  return out;
}

MissionBound mission_bound(const scenario::Scenario& s, const MissionResult& mission, const MissionOverrides& overrides) {
  const SensorModel sensing = sensor_model(s, overrides);
  return mission_bound(mission, sensing.model, sensing.sigma_rad, control::trusted_references(s.mission(), mission.formation), sensing.snapshots,
                       s.mission().noise().drift_m());
}

}  // namespace swarm::sim
