#include "swarm/control/flight_controller.hpp"

#include "swarm/positioning/chi_square.hpp"
#include "swarm/positioning/geometry.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace swarm::control {
namespace {

using positioning::Vec2;

// The follower's velocity relative to the rotating track frame, at position p, flying at `psi` to
// the track.
Vec2 frame_velocity(const FlightState& s, double psi, const Vec2& p) {
  return s.own_speed_mps * Vec2(std::cos(psi), std::sin(psi)) - Vec2(s.leader_speed_mps, 0.0) +
         s.leader_turn_rate_rad_s * Vec2(p.y(), -p.x());
}

}  // namespace

FlightController::FlightController(Formation formation, FlightGains gains) : formation_(std::move(formation)), gains_(gains) {
  int n = 0;
  for (const Slot& s : formation_.slots())
    if (s.id != formation_.origin_id()) followers_.emplace(s.id, Follower{n++, false, false, true, DiscretePid(gains.speed), DiscretePid(gains.heading)});
  track_error_ = 2 * n;
  x_ = Eigen::VectorXd::Zero(2 * n + 1);
  p_ = Eigen::MatrixXd::Zero(2 * n + 1, 2 * n + 1);
  for (const auto& [id, f] : followers_) place_on_slot(id, f, gains_.start_on_slot.count(id) ? 0.0 : gains_.slot_prior_m);
  p_(track_error_, track_error_) = gains_.imu_heading_noise_rad * gains_.imu_heading_noise_rad;
}

void FlightController::place_on_slot(int id, const Follower& f, double sigma_m) {
  const int i = 2 * f.index;
  x_.segment<2>(i) = *formation_.slot(id);
  p_.middleRows<2>(i).setZero();
  p_.middleCols<2>(i).setZero();
  p_.block<2, 2>(i, i) = Eigen::Matrix2d::Identity() * sigma_m * sigma_m;
}

void FlightController::on_announcement(double weight) {
  // The heading in use is (1 - w) of the old one, flown on (its error carried), and w of the leader's
  // IMU reading (an error of its own).
  const double keep = 1.0 - weight, sigma = gains_.imu_heading_noise_rad;
  x_(track_error_) *= keep;
  p_.row(track_error_) *= keep;
  p_.col(track_error_) *= keep;
  p_(track_error_, track_error_) += weight * weight * sigma * sigma;
}

double FlightController::heading_to_true_track(const FlightState& s) const {
  return positioning::wrap_angle(s.own_heading_rad - s.leader_heading_rad + x_(track_error_));
}

void FlightController::propagate(int id, const FlightState& s, double dt_s) {
  const auto it = followers_.find(id);
  if (it == followers_.end()) return;
  const int i = 2 * it->second.index;
  const Vec2 p = x_.segment<2>(i);
  const double psi = heading_to_true_track(s);
  x_.segment<2>(i) = p + dt_s * frame_velocity(s, psi, p);
  // The frame's rotation carries the position's error with it: ∂(p + dt v(p))/∂p = I + dt ω [[0,1],[-1,0]];
  // the track heading's error turns the velocity flown: ∂/∂b = dt v (-sin ψ, cos ψ).
  Eigen::Matrix2d f = Eigen::Matrix2d::Identity();
  f(0, 1) = dt_s * s.leader_turn_rate_rad_s;
  f(1, 0) = -dt_s * s.leader_turn_rate_rad_s;
  const Vec2 g = dt_s * s.own_speed_mps * Vec2(-std::sin(psi), std::cos(psi));
  p_.middleRows<2>(i) = (f * p_.middleRows<2>(i) + g * p_.row(track_error_)).eval();
  p_.middleCols<2>(i) = (p_.middleCols<2>(i) * f.transpose() + p_.col(track_error_) * g.transpose()).eval();
  const double q = gains_.dead_reckoning_noise_m;
  p_.block<2, 2>(i, i) += Eigen::Matrix2d::Identity() * q * q * dt_s;
}

namespace {

// One bearing fix linearised (BEARINGS: β_e = atan2(e - x) - ψ, per emitter e; pair angles are the
// same equations with ψ eliminated). u = (x, ψ) solves them for the believed emitters ê, so
// u - u_true = B (e - ê) + C Jᵤᵀ n, with Jᵤ = ∂β/∂u, Jₑ = ∂β/∂e, C = (JᵤᵀJᵤ)⁻¹ and B = C JᵤᵀJₑ.
struct Linearised {
  Eigen::Matrix3d c;       // (JᵤᵀJᵤ)⁻¹: the fix's covariance per unit bearing variance
  Eigen::MatrixXd b;       // 3 × 2E
};

std::optional<Linearised> linearise(const Vec2& x, const std::vector<std::pair<int, Vec2>>& emitters) {
  const auto e = static_cast<Eigen::Index>(emitters.size());
  if (e < 3) return std::nullopt;
  Eigen::MatrixXd ju(e, 3), je = Eigen::MatrixXd::Zero(e, 2 * e);
  for (Eigen::Index k = 0; k < e; ++k) {
    const Vec2 d = emitters[static_cast<std::size_t>(k)].second - x;
    const double d2 = d.squaredNorm();
    if (!(d2 > 1e-6)) return std::nullopt;
    ju.row(k) << d.y() / d2, -d.x() / d2, -1.0;
    je.block<1, 2>(k, 2 * k) << -d.y() / d2, d.x() / d2;
  }
  const Eigen::Matrix3d info = ju.transpose() * ju;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(info);
  if (!lu.isInvertible() || lu.rcond() < 1e-12) return std::nullopt;
  Linearised l;
  l.c = lu.inverse();
  l.b = l.c * ju.transpose() * je;
  return l;
}

}  // namespace

int FlightController::on_round(const std::vector<Fix>& fixes) {
  // Rows: two per fix (its position), one more per fix with a heading to compare with the IMU's.
  struct Rows {
    const Fix* fix;
    int col;  // the receiver's first column in the state
    std::optional<Linearised> lin;
    bool heading;
  };
  std::vector<Rows> rows;
  Eigen::Index m = 0;
  for (const Fix& f : fixes) {
    const auto follower = followers_.find(f.drone);
    if (follower == followers_.end()) continue;
    // One non-finite number would poison every follower's estimate through the joint update.
    const auto finite = [](const std::optional<double>& v) { return !v || std::isfinite(*v); };
    if (!f.position.allFinite() || !f.covariance.allFinite() || !finite(f.fix_heading_rad) || !finite(f.heading_to_track_rad)) continue;
    if (std::any_of(f.emitters.begin(), f.emitters.end(), [](const auto& e) { return !e.second.allFinite(); })) continue;
    follower->second.fixed = true;
    Rows r{&f, 2 * follower->second.index, linearise(f.position, f.emitters), false};
    r.heading = r.lin && f.fix_heading_rad && f.heading_to_track_rad;
    m += r.heading ? 3 : 2;
    rows.push_back(std::move(r));
  }
  if (rows.empty()) return 0;
  const Eigen::Index n = x_.size();
  Eigen::VectorXd y(m);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(m, n), noise = Eigen::MatrixXd::Zero(m, m);
  const double floor = gains_.fix_noise_floor_m;
  Eigen::Index row = 0;
  for (const Rows& r : rows) {
    const Fix& f = *r.fix;
    const int i = r.col;
    const Eigen::Index size = r.heading ? 3 : 2;
    Eigen::VectorXd predicted(size);
    predicted.head<2>() = x_.segment<2>(i);
    h.block<2, 2>(row, i) = Eigen::Matrix2d::Identity();
    if (r.heading) {
      // The fix's heading is against the true track; the IMU's against the track in use, off by b.
      predicted(2) = x_(track_error_);
      h(row + 2, track_error_) = 1.0;
    }
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(size, size);
    cov.topLeftCorner<2, 2>() = f.covariance;
    if (r.lin) {
      // The emitters' part: each follower emitter's error (state minus what it was believed at).
      for (std::size_t k = 0; k < f.emitters.size(); ++k) {
        const auto e = followers_.find(f.emitters[k].first);
        if (e == followers_.end()) continue;  // the leader: exact
        const int j = 2 * e->second.index;
        const Eigen::MatrixXd bk = r.lin->b.block(0, static_cast<Eigen::Index>(2 * k), size, 2);
        h.block(row, j, size, 2) += bk;
        predicted += bk * (x_.segment<2>(j) - f.emitters[k].second);
      }
      // The bearing noise, scaled so the position block is what positioning reported.
      const double scale = f.covariance.trace() / r.lin->c.topLeftCorner<2, 2>().trace();
      cov = scale * r.lin->c.topLeftCorner(size, size);
    }
    cov.topLeftCorner<2, 2>() += Eigen::Matrix2d::Identity() * floor * floor;
    y.segment<2>(row) = f.position - predicted.head<2>();
    if (r.heading) {
      y(row + 2) = positioning::wrap_angle(*f.fix_heading_rad - *f.heading_to_track_rad) - predicted(2);
      cov(2, 2) += gains_.imu_heading_noise_rad * gains_.imu_heading_noise_rad;
    }
    noise.block(row, row, size, size) = cov;
    row += size;
  }
  // Each fix's innovation against the prediction (NIS, χ² of its rows fault-free): a fix off by more
  // than its own and the filter's uncertainty explain is a fault the snapshot's test missed and is
  // left out. Two refused in a row that agree with each other (their difference what the filter
  // predicted the follower to fly in between) say the filter is what is wrong: the follower is
  // re-acquired from the newer one instead of being refused for ever.
  std::vector<Eigen::Index> keep;
  std::vector<const Rows*> reacquire;  // re-initialised after the update (the others' rows were built on the old state)
  int taken = 0;
  {
    Eigen::Index at = 0;
    for (const Rows& r : rows) {
      const Eigen::Index size = r.heading ? 3 : 2;
      const Eigen::MatrixXd hb = h.middleRows(at, size);
      const Eigen::MatrixXd sb = hb * p_ * hb.transpose() + noise.block(at, at, size, size);
      const Eigen::VectorXd yb = y.segment(at, size);
      const double nis = yb.dot(sb.ldlt().solve(yb));
      Follower& f = followers_.at(r.fix->drone);
      const Vec2 estimate = x_.segment<2>(r.col);
      if (nis <= positioning::chi_square_quantile(1.0 - gains_.innovation_false_alarm, static_cast<int>(size))) {
        f.refused = 0;
        ++taken;
        for (Eigen::Index k = 0; k < size; ++k) keep.push_back(at + k);
      } else {
        const Vec2 moved_fix = r.fix->position - f.refused_fix, moved_estimate = estimate - f.refused_estimate;
        const double spread = std::sqrt(r.fix->covariance.trace() + f.refused_fix_variance) + gains_.fix_noise_floor_m;
        if (f.refused > 0 && (moved_fix - moved_estimate).norm() <= 3.0 * spread) {
          reacquire.push_back(&r);
          f.refused = 0;
          ++reacquired_;
        } else {
          ++f.refused;
          f.refused_fix = r.fix->position;
          f.refused_estimate = estimate;
          f.refused_fix_variance = r.fix->covariance.trace();
        }
        ++refused_;
      }
      at += size;
    }
  }
  // A re-acquired follower starts again from its fix, uncorrelated with the others.
  auto reinitialise = [&] {
    for (const Rows* r : reacquire) {
      Follower& f = followers_.at(r->fix->drone);
      place_on_slot(r->fix->drone, f, 0.0);
      x_.segment<2>(r->col) = r->fix->position;
      p_.block<2, 2>(r->col, r->col) = r->fix->covariance + Eigen::Matrix2d::Identity() * gains_.fix_noise_floor_m * gains_.fix_noise_floor_m;
    }
  };
  if (keep.empty()) {
    reinitialise();
    return 0;
  }
  if (static_cast<Eigen::Index>(keep.size()) < m) {
    const auto k = static_cast<Eigen::Index>(keep.size());
    Eigen::VectorXd y2(k);
    Eigen::MatrixXd h2(k, n), noise2(k, k);
    for (Eigen::Index a = 0; a < k; ++a) {
      y2(a) = y(keep[static_cast<std::size_t>(a)]);
      h2.row(a) = h.row(keep[static_cast<std::size_t>(a)]);
      for (Eigen::Index b = 0; b < k; ++b) noise2(a, b) = noise(keep[static_cast<std::size_t>(a)], keep[static_cast<std::size_t>(b)]);
    }
    y = std::move(y2);
    h = std::move(h2);
    noise = std::move(noise2);
  }
  const Eigen::MatrixXd ph = p_ * h.transpose();
  const Eigen::MatrixXd innovation = h * ph + noise;
  const Eigen::LDLT<Eigen::MatrixXd> solve(innovation);
  if (solve.info() != Eigen::Success) {
    reinitialise();
    return 0;
  }
  if (!together_) ++rounds_apart_;  // a round with fixes (rows holds at least one)
  const Eigen::MatrixXd k = solve.solve(ph.transpose()).transpose();
  x_ += k * y;
  // Joseph form: stays symmetric and positive semi-definite however small the fix noise.
  const Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n) - k * h;
  p_ = a * p_ * a.transpose() + k * noise * k.transpose();
  p_ = 0.5 * (p_ + p_.transpose());
  reinitialise();
  return taken;
}

FlightCommand FlightController::step(int id, const FlightState& s) {
  Follower& f = followers_.at(id);
  const double known = sigma(f);
  // A follower known only from the prior (a reference on its slot) copies the leader until its first
  // fix: steering on the IMU's heading noise alone would only walk it off the slot.
  if (f.fixed && known <= gains_.correct_below_m) f.acquired = true;
  else if (known > 3.0 * gains_.correct_below_m) f.acquired = false;
  if (!gains_.correction || !f.acquired || !formation_acquired()) return {s.leader_speed_mps, s.leader_turn_rate_rad_s};
  const Vec2 estimate = position(f);
  const double omega = s.leader_turn_rate_rad_s;
  const Vec2 slot = *formation_.slot(id);
  // The slot's own motion while the formation turns as a rigid body about the leader: ground velocity
  // v_l x̂ + ω ẑ × slot, in the track frame. It is the feedforward the PID corrects around (the seed's
  // offsets E_i and H_i for a turning formation).
  const Vec2 v_slot(s.leader_speed_mps - omega * slot.y(), omega * slot.x());
  const double speed_ff = v_slot.norm();
  const double heading_ff = std::atan2(v_slot.y(), v_slot.x());  // relative to the track
  const double psi = heading_to_true_track(s);
  const Vec2 v_frame = frame_velocity(s, psi, estimate);
  const Vec2 error = slot - estimate;
  // Seed eqs. (22)-(23): speed on the along-track error and the relative speed (zero on the slot).
  const double e = weighted_error(gains_.speed_error, error.x(), -v_frame.x());
  // Seed eqs. (24)-(26): heading on the cross-track error and Δρ, the heading difference to what the
  // slot needs (the leader's heading on a straight leg).
  const double e_heading = weighted_error(gains_.heading_error, error.y(), positioning::wrap_angle(heading_ff - psi));
  return {speed_ff + f.speed.update(e), omega + f.heading.update(e_heading)};
}

double FlightController::sigma(const Follower& f) const {
  return std::sqrt(p_.block<2, 2>(2 * f.index, 2 * f.index).trace());
}

bool FlightController::formation_acquired() {
  if (together_) return true;
  together_ = rounds_apart_ > kRoundsApart || std::all_of(followers_.begin(), followers_.end(), [&](const auto& kv) {
                const Follower& f = kv.second;
                return !f.present || (f.fixed && sigma(f) <= gains_.correct_below_m);
              });
  return together_;
}

void FlightController::drone_lost(int id) {
  if (const auto it = followers_.find(id); it != followers_.end()) it->second.present = false;
}

void FlightController::drone_joined(int id) {
  const auto it = followers_.find(id);
  if (it == followers_.end() || it->second.present) return;
  // Not propagated while away: what the filter held of it says nothing now.
  Follower& f = it->second;
  f.present = true;
  f.fixed = f.acquired = false;
  f.speed = DiscretePid(gains_.speed);
  f.heading = DiscretePid(gains_.heading);
  place_on_slot(id, f, gains_.slot_prior_m);
}

std::optional<Vec2> FlightController::estimate(int id) const {
  const auto it = followers_.find(id);
  return it == followers_.end() ? std::nullopt : std::optional<Vec2>(position(it->second));
}

std::optional<Eigen::Matrix2d> FlightController::covariance(int id) const {
  const auto it = followers_.find(id);
  if (it == followers_.end()) return std::nullopt;
  return p_.block<2, 2>(2 * it->second.index, 2 * it->second.index);
}

}  // namespace swarm::control
