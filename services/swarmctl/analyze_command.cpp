#include "analyze_command.hpp"

#include "swarm/control/formation.hpp"
#include "swarm/positioning/geometry.hpp"
#include "swarm/positioning/locate.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <numbers>
#include <ostream>
#include <random>

namespace swarm::cli {
namespace {

using positioning::Vec2;

struct Tally {
  int cases = 0;
  int unique_correct = 0;
  int ambiguous = 0;
  int wrong = 0;
  int failed = 0;  // other errors (degenerate geometry, ...)
};

}  // namespace

int run_analyze_unknown_emitters(const AnalyzeOptions& o, std::ostream& out) {
  // The contest geometry: FY00 in the centre, FY01..FY09 on the 100 m circle; FY00 and FY01 known.
  const control::Formation f = control::Formation::circle(100.0, 9);
  const double sigma = o.sigma_deg * std::numbers::pi / 180.0;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> direction(0.0, 2.0 * std::numbers::pi);

  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::map<int, std::pair<Tally, Tally>> results;  // extra → (no prior, prior)
  for (int k : o.extra) {
    if (k < 1 || k > 7) continue;
    auto& [without, with] = results[k];
    for (int receiver = 2; receiver <= 9; ++receiver) {
      std::vector<int> slots;
      for (int s = 2; s <= 9; ++s)
        if (s != receiver) slots.push_back(s);
      const double a = direction(rng);
      const Vec2 p = *f.slot(receiver) + o.deviation_m * Vec2(std::cos(a), std::sin(a));
      for (unsigned mask = 0; mask < (1u << slots.size()); ++mask) {
        if (std::popcount(mask) != k) continue;
        // Sources: FY00, FY01 known; the chosen slots anonymous, named s1.. in slot order.
        std::vector<std::pair<positioning::SourceRef, Vec2>> sources{{0, *f.slot(0)}, {1, *f.slot(1)}};
        positioning::Assignment truth;
        for (std::size_t i = 0; i < slots.size(); ++i) {
          if (!(mask >> i & 1u)) continue;
          const std::string name = fmt::format("s{}", truth.size() + 1);
          truth[name] = slots[i];
          sources.emplace_back(name, *f.slot(slots[i]));
        }
        positioning::LocateRequest r;
        r.emitters = {{0, *f.slot(0)}, {1, *f.slot(1)}};
        for (int s : slots) r.candidates.push_back({s, *f.slot(s)});
        r.sigma_rad = sigma > 0 ? sigma : 1e-6;
        const double heading = direction(rng);
        for (std::size_t i = 0; i < sources.size(); ++i) {
          if (o.bearings) {
            r.bearings.push_back({sources[i].first, positioning::wrap_angle(positioning::bearing_to(p, sources[i].second) - heading +
                                                                            (sigma > 0 ? sigma * noise(rng) : 0.0))});
            continue;
          }
          for (std::size_t j = i + 1; j < sources.size(); ++j) {
            const double angle = positioning::subtended_angle(p, sources[i].second, sources[j].second) + (sigma > 0 ? sigma * noise(rng) : 0.0);
            r.angles.push_back({sources[i].first, sources[j].first, std::clamp(angle, 1e-9, std::numbers::pi - 1e-9)});
          }
        }
        for (int use_prior = 0; use_prior < 2; ++use_prior) {
          Tally& t = use_prior ? with : without;
          positioning::LocateRequest q = r;
          if (use_prior) q.prior = positioning::Prior{*f.slot(receiver), std::max(20.0, 3.0 * o.deviation_m)};
          const auto fix = positioning::locate(q);
          ++t.cases;
          if (fix) {
            (fix->assignment == truth ? t.unique_correct : t.wrong)++;
          } else if (fix.error().code == positioning::ErrorCode::ambiguous_assignment ||
                     fix.error().code == positioning::ErrorCode::ambiguous_position) {
            ++t.ambiguous;
          } else {
            ++t.failed;
          }
        }
      }
    }
  }

  auto row = [&](int k, bool prior, const Tally& t) {
    rows.push_back({{"extra", k}, {"prior", prior}, {"cases", t.cases}, {"unique_correct", t.unique_correct},
                    {"ambiguous", t.ambiguous}, {"wrong", t.wrong}, {"failed", t.failed}});
  };
  int smallest_without = -1, smallest_with = -1;
  for (const auto& [k, pair] : results) {
    row(k, false, pair.first);
    row(k, true, pair.second);
    if (smallest_without < 0 && pair.first.unique_correct == pair.first.cases) smallest_without = k;
    if (smallest_with < 0 && pair.second.unique_correct == pair.second.cases) smallest_with = k;
  }
  if (o.json) {
    nlohmann::ordered_json j;
    j["model"] = o.bearings ? "bearings" : "pair_angles";
    j["deviation_m"] = o.deviation_m;
    j["sigma_deg"] = o.sigma_deg;
    j["rows"] = rows;
    j["smallest_extra_all_unique_without_prior"] = smallest_without < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(smallest_without);
    j["smallest_extra_all_unique_with_prior"] = smallest_with < 0 ? nlohmann::ordered_json() : nlohmann::ordered_json(smallest_with);
    out << j.dump() << "\n";
    return 0;
  }
  out << fmt::format("unknown emitters on the 100 m circle: FY00 and FY01 known, {} measured, receivers {} m off their slots, σ = {}°\n",
                     o.bearings ? "bearings" : "pair angles", o.deviation_m, o.sigma_deg);
  out << fmt::format("{:>6} {:>6} {:>6} {:>15} {:>10} {:>6} {:>7}\n", "extra", "prior", "cases", "unique+correct", "ambiguous", "wrong",
                     "failed");
  for (const auto& r : rows)
    out << fmt::format("{:>6} {:>6} {:>6} {:>15} {:>10} {:>6} {:>7}\n", r["extra"].get<int>(), r["prior"].get<bool>() ? "yes" : "no",
                       r["cases"].get<int>(), r["unique_correct"].get<int>(), r["ambiguous"].get<int>(), r["wrong"].get<int>(),
                       r["failed"].get<int>());
  auto smallest = [](int v) { return v < 0 ? std::string("none of those tried") : std::to_string(v); };
  out << fmt::format("smallest number of extra emitters with every case unique: {} without the prior, {} with it\n", smallest(smallest_without),
                     smallest(smallest_with));
  return 0;
}

}  // namespace swarm::cli
