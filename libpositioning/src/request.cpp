#include "request.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <unordered_map>

namespace swarm::positioning::detail {
namespace {

std::string describe(const SourceRef& ref) {
  return std::holds_alternative<EmitterId>(ref) ? fmt::format("FY{:02d}", std::get<EmitterId>(ref))
                                                : fmt::format("signal '{}'", std::get<std::string>(ref));
}

bool finite(const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); }

// Resolves emitter references to indices; anonymous signals get the slots after the known emitters.
class Resolver {
 public:
  Resolver(const std::vector<EmitterId>& known, std::vector<std::string>& signals, bool have_candidates)
      : signals_(signals), have_candidates_(have_candidates) {
    for (std::size_t i = 0; i < known.size(); ++i) index_[known[i]] = static_cast<int>(i);
    known_count_ = static_cast<int>(known.size());
  }

  // `where` names the measurement in an error message; formatted only for one.
  template <class Where>
  std::optional<Error> resolve(const SourceRef& ref, const Where& where, int& out) {
    if (const auto* id = std::get_if<EmitterId>(&ref)) {
      const auto it = index_.find(*id);
      if (it == index_.end())
        return make_error(ErrorCode::unknown_emitter,
                          fmt::format("{} references FY{:02d}, which is not among the emitters", where(), *id));
      out = it->second;
      return std::nullopt;
    }
    const std::string& name = std::get<std::string>(ref);
    if (name.empty()) return make_error(ErrorCode::invalid_input, fmt::format("{} has an empty signal name", where()));
    if (!have_candidates_)
      return make_error(ErrorCode::unknown_emitter,
                        fmt::format("{} references anonymous signal '{}' but no candidate slots were given", where(), name));
    const auto it = std::find(signals_.begin(), signals_.end(), name);
    out = known_count_ + static_cast<int>(it - signals_.begin());
    if (it == signals_.end()) signals_.push_back(name);
    return std::nullopt;
  }

 private:
  std::unordered_map<EmitterId, int> index_;
  std::vector<std::string>& signals_;
  int known_count_ = 0;
  bool have_candidates_;
};

std::optional<Error> check_distinct_positions(const std::vector<Emitter>& emitters, const char* what) {
  std::vector<Vec2> points;
  for (const Emitter& e : emitters) points.push_back(e.position);
  const double tol = 1e-9 * layout_scale(points);
  for (std::size_t i = 0; i < emitters.size(); ++i)
    for (std::size_t j = i + 1; j < emitters.size(); ++j)
      if ((emitters[i].position - emitters[j].position).norm() <= tol)
        return make_error(ErrorCode::coincident_emitters,
                          fmt::format("{} FY{:02d} and FY{:02d} are at the same position ({}, {})", what, emitters[i].id,
                                      emitters[j].id, emitters[i].position.x(), emitters[i].position.y()));
  return std::nullopt;
}

bool within_limit(const Vec2& p) { return finite(p) && p.cwiseAbs().maxCoeff() <= kMaxCoordinateM; }

std::optional<Error> check_emitters(const std::vector<Emitter>& emitters, const char* what) {
  std::set<EmitterId> ids;
  for (const Emitter& e : emitters) {
    if (!within_limit(e.position))
      return make_error(ErrorCode::invalid_input, fmt::format("{} FY{:02d} at ({}, {}) is not a finite position within ±{:g} m", what,
                                                              e.id, e.position.x(), e.position.y(), kMaxCoordinateM));
    if (!ids.insert(e.id).second)
      return make_error(ErrorCode::invalid_input, fmt::format("{} FY{:02d} is listed twice", what, e.id));
  }
  return check_distinct_positions(emitters, what);
}

}  // namespace

double layout_scale(const std::vector<Vec2>& points) {
  double scale = 1.0;
  for (const Vec2& p : points) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  return scale;
}

Result<CompiledRequest> compile_request(const LocateRequest& request) {
  CompiledRequest out;
  Problem& problem = out.problem;

  if (request.sigma_rad && !(std::isfinite(*request.sigma_rad) && *request.sigma_rad > 0.0 && *request.sigma_rad <= kMaxSigmaRad))
    return make_error(ErrorCode::invalid_input,
                      fmt::format("sigma_rad must be in (0, {}] rad, got {}", kMaxSigmaRad, *request.sigma_rad));
  out.sigma_rad = request.sigma_rad.value_or(request.options.default_sigma_rad);
  if (request.prior && !(within_limit(request.prior->position) && std::isfinite(request.prior->radius_m) &&
                         request.prior->radius_m > 0.0 && request.prior->radius_m <= kMaxCoordinateM))
    return make_error(ErrorCode::invalid_input,
                      fmt::format("prior needs a position within ±{:g} m and a radius_m in (0, {:g}]", kMaxCoordinateM, kMaxCoordinateM));
  if (!request.angles.empty() && !request.bearings.empty())
    return make_error(ErrorCode::invalid_input, "give either pair angles or bearings, not both");
  if (request.angles.empty() && request.bearings.empty())
    return make_error(ErrorCode::too_few_emitters, "no measurements: give pair angles or bearings");
  if (auto e = check_emitters(request.emitters, "emitter")) return *e;
  if (auto e = check_emitters(request.candidates, "candidate")) return *e;

  // FY00 first: closed forms take the first emitter as their reference, and FY00 is the origin.
  std::vector<Emitter> known = request.emitters;
  std::stable_partition(known.begin(), known.end(), [](const Emitter& e) { return e.id == 0; });
  for (const Emitter& e : known) {
    out.known_ids.push_back(e.id);
    problem.emitters.push_back(e.position);
  }
  for (const Emitter& c : request.candidates)
    if (std::find(out.known_ids.begin(), out.known_ids.end(), c.id) == out.known_ids.end()) out.candidates.push_back(c);

  Resolver resolver(out.known_ids, out.signals, !request.candidates.empty());
  if (!request.angles.empty()) {
    problem.model = MeasurementModel::pair_angles;
    for (std::size_t i = 0; i < request.angles.size(); ++i) {
      const PairAngle& m = request.angles[i];
      // Named only in an error (formatting it for every measurement would cost a string per angle).
      const auto where = [&] { return fmt::format("angle {} ({}, {})", i, describe(m.a), describe(m.b)); };
      if (!std::isfinite(m.rad) || m.rad <= 0.0 || m.rad >= std::numbers::pi)
        return make_error(ErrorCode::invalid_angle, fmt::format("{} = {} rad is not in (0, π)", where(), m.rad));
      IndexedAngle a{};
      a.rad = m.rad;
      if (auto e = resolver.resolve(m.a, where, a.a)) return *e;
      if (auto e = resolver.resolve(m.b, where, a.b)) return *e;
      if (a.a == a.b) return make_error(ErrorCode::invalid_input, fmt::format("{} pairs an emitter with itself", where()));
      problem.angles.push_back(a);
    }
  } else {
    problem.model = MeasurementModel::bearings;
    for (std::size_t i = 0; i < request.bearings.size(); ++i) {
      const Bearing& m = request.bearings[i];
      const auto where = [&] { return fmt::format("bearing {} ({})", i, describe(m.emitter)); };
      if (!std::isfinite(m.rad) || std::abs(m.rad) > 2.0 * std::numbers::pi)
        return make_error(ErrorCode::invalid_angle, fmt::format("{} = {} rad is not in [-2π, 2π]", where(), m.rad));
      IndexedBearing b{};
      b.rad = m.rad;
      if (auto e = resolver.resolve(m.emitter, where, b.emitter)) return *e;
      problem.bearings.push_back(b);
    }
  }
  problem.emitters.resize(out.known_ids.size() + out.signals.size(), Vec2::Zero());

  // Count the distinct emitters the measurements actually use.
  std::set<int> used;
  for (const IndexedAngle& a : problem.angles) used.insert({a.a, a.b});
  for (const IndexedBearing& b : problem.bearings) used.insert(b.emitter);
  if (used.size() < 3)
    return make_error(ErrorCode::too_few_emitters,
                      fmt::format("measurements involve {} distinct emitter(s); a fix needs at least 3", used.size()));
  if (problem.redundancy() < 0)
    return make_error(ErrorCode::too_few_emitters,
                      fmt::format("{} measurement(s) for {} unknowns", problem.measurement_count(), problem.parameter_count()));
  if (out.signals.size() > out.candidates.size())
    return make_error(ErrorCode::too_few_emitters,
                      fmt::format("{} anonymous signal(s) but only {} candidate slot(s) outside the known emitters",
                                  out.signals.size(), out.candidates.size()));
  return out;
}

}  // namespace swarm::positioning::detail
