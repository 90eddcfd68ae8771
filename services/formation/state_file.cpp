#include "state_file.hpp"

#include "swarm/state/state_file_io.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace swarm::formation_service {
namespace {

using nlohmann::json;
constexpr int kVersion = 2;  // 2: the station-keeping watch (station_until, max_rounds)
using state::kMaxCount;

}  // namespace

void write_state_file(const std::string& path, const control::MissionState& state) {
  json beliefs = json::array();
  for (const auto& [id, b] : state.beliefs)
    beliefs.push_back({{"drone", id},
                       {"x", b.position.x()},
                       {"y", b.position.y()},
                       {"cov", {b.covariance(0, 0), b.covariance(0, 1), b.covariance(1, 1)}},
                       {"trusted", b.trusted},
                       {"last_fix_round", b.last_fix_round},
                       {"last_emit_round", b.last_emit_round},
                       {"emissions", b.emissions},
                       {"last_error_m", std::min(b.last_error_m, 1e300)},
                       {"fine_rounds", b.fine_rounds},
                       {"moved_since_fix", b.moved_since_fix}});
  const json j = {{"version", kVersion},   {"round", state.round},   {"emissions_total", state.emissions_total},
                  {"converged", state.converged}, {"reported", state.reported}, {"lost", state.lost}, {"beliefs", beliefs},
                  {"station_until", state.station_until}, {"max_rounds", state.max_rounds}};
  // Durable: the formation's state is the mission's memory (once per round, the fsync is cheap).
  state::write_atomically(path, j.dump() + "\n", true);
}

control::MissionState read_state_file(const std::string& path, const control::Formation& formation) {
  const json j = state::read_object(path);
  const state::Fields top(j, path, "state");
  top.expect_version(kVersion);
  control::MissionState s;
  s.round = static_cast<int>(top.integer("round", 0, kMaxCount));
  s.emissions_total = static_cast<int>(top.integer("emissions_total", 0, kMaxCount));
  s.converged = top.boolean("converged");
  s.reported = top.boolean("reported");
  s.station_until = static_cast<int>(top.integer("station_until", 0, kMaxCount));
  s.max_rounds = static_cast<int>(top.integer("max_rounds", 0, kMaxCount));
  for (const json& id : top.array("lost")) {
    if (!id.is_number_integer() || !formation.slot(id.get<int>())) top.bad(fmt::format(".lost names {}, not a drone of the formation", id.dump()));
    s.lost.insert(id.get<int>());
  }
  const json& beliefs = top.array("beliefs");
  for (std::size_t i = 0; i < beliefs.size(); ++i) {
    const state::Fields b(beliefs[i], path, fmt::format("beliefs[{}]", i));
    const int id = static_cast<int>(b.integer("drone", 0, kMaxCount));
    if (!formation.slot(id)) b.bad(fmt::format(".drone = {} is not a drone of the formation", id));
    control::DroneBelief d;
    d.position = {b.number("x"), b.number("y")};
    const json& cov = b.array("cov");
    if (cov.size() != 3) b.bad(".cov must be [xx, xy, yy]");
    for (const json& c : cov)
      if (!c.is_number() || !std::isfinite(c.get<double>())) b.bad(".cov must hold finite numbers");
    d.covariance << cov[0].get<double>(), cov[1].get<double>(), cov[1].get<double>(), cov[2].get<double>();
    d.trusted = b.boolean("trusted");
    d.last_fix_round = static_cast<int>(b.integer("last_fix_round", -1, kMaxCount));
    d.last_emit_round = static_cast<int>(b.integer("last_emit_round", -1, kMaxCount));
    d.emissions = static_cast<int>(b.integer("emissions", 0, kMaxCount));
    d.last_error_m = b.number("last_error_m");
    d.fine_rounds = static_cast<int>(b.integer("fine_rounds", 0, kMaxCount));
    d.moved_since_fix = b.boolean("moved_since_fix");
    if (!s.beliefs.emplace(id, d).second) b.bad(fmt::format(".drone = {} is listed twice", id));
  }
  return s;
}

}  // namespace swarm::formation_service
