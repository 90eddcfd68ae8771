#include "swarm/control/information.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>

namespace swarm::control {

using positioning::Vec2;

std::vector<int> InformationHistory::drones() const {
  std::vector<int> out;
  for (const auto& [ij, v] : info_)
    if (ij.first == ij.second) out.push_back(ij.first);
  return out;
}

void InformationHistory::add(const positioning::InformationPrior& round, const std::vector<int>& ids, const std::map<int, Vec2>& at) {
  for (const positioning::InformationBlock& b : round.blocks) {
    auto [it, fresh] = info_.try_emplace({ids[b.row], ids[b.col]}, Eigen::Matrix2d::Zero());
    it->second += b.value;
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (!holds(ids[i])) continue;
    if (i < round.eta.size()) eta_.try_emplace(ids[i], Vec2::Zero()).first->second += round.eta[i];
    const auto odo = at.find(ids[i]);
    at_[ids[i]] = odo != at.end() ? odo->second : Vec2::Zero();
  }
  constant_ += round.constant;
  measurements_ += round.measurements;
  parameters_ += round.parameters;
}

std::map<int, Eigen::Matrix2d> InformationHistory::links_to(int drone) const {
  std::map<int, Eigen::Matrix2d> link;
  for (const auto& [ij, v] : info_)
    if (ij.second == drone && ij.first != drone) link[ij.first] = v;
  return link;
}

void InformationHistory::marginalise_out(int drone) {
  const auto kk = info_.find({drone, drone});
  if (kk != info_.end()) {
    const Eigen::Matrix2d inverse = (kk->second + 1e-12 * std::max(kk->second.trace(), 1e-300) * Eigen::Matrix2d::Identity()).inverse();
    const std::map<int, Eigen::Matrix2d> link = links_to(drone);
    const auto e = eta_.find(drone);
    const Vec2 eta_k = e != eta_.end() ? e->second : Vec2::Zero();
    for (const auto& [i, lik] : link) {
      for (const auto& [j, ljk] : link) {
        auto [it, fresh] = info_.try_emplace({i, j}, Eigen::Matrix2d::Zero());
        it->second -= lik * inverse * ljk.transpose();
      }
      eta_.try_emplace(i, Vec2::Zero()).first->second -= lik * inverse * eta_k;
    }
    constant_ -= eta_k.dot(inverse * eta_k);
    parameters_ += 2;
    std::erase_if(info_, [&](const auto& kv) { return kv.first.first == drone || kv.first.second == drone; });
  }
  eta_.erase(drone);
  at_.erase(drone);
}

void InformationHistory::add_drift(double variance_m2, double sigma_rad) {
  if (!(variance_m2 > 0.0) || !(sigma_rad > 0.0)) return;
  const double s = sigma_rad * sigma_rad / variance_m2;
  for (int k : drones()) {
    const Eigen::Matrix2d inverse = (info_.at({k, k}) + s * Eigen::Matrix2d::Identity()).inverse();
    const std::map<int, Eigen::Matrix2d> link = links_to(k);
    const auto e = eta_.find(k);
    const Vec2 eta_k = e != eta_.end() ? e->second : Vec2::Zero();
    for (const auto& [i, lik] : link) {
      for (const auto& [j, ljk] : link) info_.try_emplace({i, j}, Eigen::Matrix2d::Zero()).first->second -= lik * inverse * ljk.transpose();
      eta_.try_emplace(i, Vec2::Zero()).first->second -= lik * inverse * eta_k;
      const Eigen::Matrix2d coupling = s * lik * inverse;
      info_.at({i, k}) = coupling;
      info_.at({k, i}) = coupling.transpose();
    }
    // sI − s²A⁻¹ = s·A⁻¹·Λ_kk (A = Λ_kk + sI), written so that a tiny drift (s ≫ Λ_kk) does not cancel.
    const Eigen::Matrix2d kk = s * inverse * info_.at({k, k});
    info_.at({k, k}) = 0.5 * (kk + kk.transpose());
    constant_ -= eta_k.dot(inverse * eta_k);
    if (e != eta_.end()) e->second = s * inverse * eta_k;
    measurements_ += 2;  // the drift's two components, each weighed as a measurement
    parameters_ += 2;    // the old position, now a nuisance parameter
  }
}

void InformationHistory::retain(const SwarmBelief& beliefs) {
  for (int id : drones()) {
    const auto b = beliefs.find(id);
    if (b == beliefs.end() || b->second.trusted) marginalise_out(id);
  }
}

void InformationHistory::carry(const std::map<int, Vec2>& now) {
  std::vector<int> gone;
  for (const auto& [id, at] : at_)
    if (!now.count(id)) gone.push_back(id);
  for (int id : gone) marginalise_out(id);
  std::map<int, Vec2> d, lambda_d;
  for (const auto& [id, at] : at_) d[id] = now.at(id) - at;
  for (const auto& [ij, v] : info_) lambda_d.try_emplace(ij.first, Vec2::Zero()).first->second += v * d.at(ij.second);
  for (auto& [id, eta] : eta_) {
    const auto ld = lambda_d.find(id);
    const Vec2 step = ld != lambda_d.end() ? ld->second : Vec2::Zero();
    constant_ += d.at(id).dot(step) + 2.0 * eta.dot(d.at(id));
    eta += step;
  }
  for (auto& [id, at] : at_) at = now.at(id);
}

positioning::InformationPrior InformationHistory::to_prior(const std::map<int, int>& node, std::size_t nodes) const {
  positioning::InformationPrior prior;
  for (const auto& [ij, v] : info_) prior.blocks.push_back({node.at(ij.first), node.at(ij.second), v});
  prior.eta.assign(nodes, Vec2::Zero());
  for (const auto& [id, eta] : eta_) prior.eta[node.at(id)] = eta;
  prior.constant = constant_;
  prior.measurements = measurements_;
  prior.parameters = parameters_;
  return prior;
}

positioning::InformationPrior InformationHistory::marginal(const std::map<int, int>& node, std::size_t nodes) const {
  // Dense index: kept drones first, then the rest.
  std::vector<int> kept, rest;
  for (int id : drones()) (node.count(id) ? kept : rest).push_back(id);
  std::map<int, int> at;
  for (int id : kept) at[id] = static_cast<int>(at.size());
  for (int id : rest) at[id] = static_cast<int>(at.size());
  const int k = 2 * static_cast<int>(kept.size()), n = 2 * static_cast<int>(at.size());
  Eigen::MatrixXd lambda = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd eta = Eigen::VectorXd::Zero(n);
  for (const auto& [ij, v] : info_) lambda.block<2, 2>(2 * at.at(ij.first), 2 * at.at(ij.second)) = v;
  for (const auto& [id, e] : eta_)
    if (at.count(id)) eta.segment<2>(2 * at.at(id)) = e;
  Eigen::MatrixXd kk = lambda.topLeftCorner(k, k);
  Eigen::VectorXd ek = eta.head(k);
  double constant = constant_;
  if (n > k) {
    Eigen::MatrixXd rr = lambda.bottomRightCorner(n - k, n - k);
    rr.diagonal().array() += 1e-12 * std::max(rr.diagonal().maxCoeff(), 1e-300);
    const Eigen::LDLT<Eigen::MatrixXd> f(rr);
    const Eigen::MatrixXd kr = lambda.topRightCorner(k, n - k);
    const Eigen::VectorXd er = eta.tail(n - k);
    kk -= kr * f.solve(kr.transpose());
    ek -= kr * f.solve(er);
    constant -= er.dot(f.solve(er));
  }
  positioning::InformationPrior p;
  p.eta.assign(nodes, Vec2::Zero());
  for (std::size_t a = 0; a < kept.size(); ++a) {
    const int ia = static_cast<int>(a);
    p.eta[node.at(kept[a])] = ek.segment<2>(2 * ia);
    for (std::size_t b = 0; b < kept.size(); ++b) {
      const Eigen::Matrix2d v = kk.block<2, 2>(2 * ia, 2 * static_cast<int>(b));
      if (!v.isZero(0.0)) p.blocks.push_back({node.at(kept[a]), node.at(kept[b]), v});
    }
  }
  p.constant = constant;
  p.measurements = measurements_;
  p.parameters = parameters_ + 2 * static_cast<int>(rest.size());
  return p;
}

}  // namespace swarm::control
