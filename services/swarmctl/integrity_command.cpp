#include "integrity_command.hpp"

#include "bound_command.hpp"
#include "round_report.hpp"
#include "swarm/control/scenario_config.hpp"
#include "swarm/sim/integrity_tally.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <ostream>

namespace swarm::cli {
namespace {

// The diagram's axes: decades from 1 cm to 1 km, 12 bins a decade.
constexpr double kLo = -2.0, kHi = 3.0;
constexpr int kBinsPerDecade = 12;
constexpr int kBins = static_cast<int>((kHi - kLo) * kBinsPerDecade);
constexpr double kSize = 480.0, kMargin = 60.0;

int bin_of(double metres) {
  const double l = std::log10(std::max(metres, 1e-300));
  return std::clamp(static_cast<int>(std::floor((l - kLo) * kBinsPerDecade)), 0, kBins - 1);
}
double px(double metres) { return kMargin + (std::log10(std::max(metres, 1e-300)) - kLo) / (kHi - kLo) * kSize; }
double py(double metres) { return kMargin + kSize - (std::log10(std::max(metres, 1e-300)) - kLo) / (kHi - kLo) * kSize; }

}  // namespace

std::string render_stanford_svg(const std::vector<sim::IntegritySample>& samples, double alert_limit_m, const std::string& title) {
  std::map<std::pair<int, int>, long> counts;
  long most = 1;
  for (const sim::IntegritySample& s : samples) {
    if (s.state == positioning::IntegrityState::alert || !std::isfinite(s.protection_level_m)) continue;
    most = std::max(most, ++counts[{bin_of(s.protection_level_m), bin_of(s.error_m)}]);
  }
  const double w = kSize / kBins;
  std::string svg = fmt::format(R"svg(<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}" font-family="DejaVu Sans, sans-serif" font-size="12">)svg",
                                kSize + 2 * kMargin + 80, kSize + 2 * kMargin);
  svg += fmt::format(R"svg(<rect x="{0}" y="{0}" width="{1}" height="{1}" fill="#fff" stroke="#000"/>)svg", kMargin, kSize);
  svg += fmt::format(R"svg(<text x="{}" y="24" font-size="14">{}</text>)svg", kMargin, title);
  // Counts on a log colour scale (1 → light, most → dark).
  for (const auto& [cell, n] : counts) {
    const double t = std::log(static_cast<double>(n)) / std::log(static_cast<double>(std::max(most, 2L)));
    const int shade = static_cast<int>(220 - 200 * t);
    svg += fmt::format(R"svg(<rect x="{:.2f}" y="{:.2f}" width="{:.2f}" height="{:.2f}" fill="rgb({},{},255)"/>)svg", kMargin + cell.first * w,
                       kMargin + kSize - (cell.second + 1) * w, w, w, shade, shade);
  }
  for (int d = static_cast<int>(kLo); d <= static_cast<int>(kHi); ++d) {
    const double m = std::pow(10.0, d);
    svg += fmt::format(R"svg(<line x1="{0:.1f}" y1="{1}" x2="{0:.1f}" y2="{2}" stroke="#ccc"/><text x="{0:.1f}" y="{3}" text-anchor="middle">{4:g}</text>)svg", px(m),
                       kMargin, kMargin + kSize, kMargin + kSize + 16, m);
    svg += fmt::format(R"svg(<line x1="{1}" y1="{0:.1f}" x2="{2}" y2="{0:.1f}" stroke="#ccc"/><text x="{3}" y="{0:.1f}" text-anchor="end">{4:g}</text>)svg", py(m),
                       kMargin, kMargin + kSize, kMargin - 6, m);
  }
  // error = PL (above it: misleading), PL = AL (right of it: unavailable), error = AL.
  svg += fmt::format(R"svg(<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#000" stroke-width="1.5"/>)svg", px(1e-2), py(1e-2), px(1e3), py(1e3));
  if (alert_limit_m > 0) {
    svg += fmt::format(R"svg(<line x1="{0:.1f}" y1="{1}" x2="{0:.1f}" y2="{2}" stroke="#c00" stroke-width="1.5"/>)svg", px(alert_limit_m), kMargin, kMargin + kSize);
    svg += fmt::format(R"svg(<line x1="{1}" y1="{0:.1f}" x2="{2}" y2="{0:.1f}" stroke="#c00" stroke-width="1.5" stroke-dasharray="4 3"/>)svg", py(alert_limit_m), kMargin,
                       kMargin + kSize);
  }
  svg += fmt::format(R"svg(<text x="{}" y="{}" text-anchor="middle">horizontal protection level (m)</text>)svg", kMargin + kSize / 2, kMargin + kSize + 36);
  svg += fmt::format(R"svg(<text transform="translate(16,{}) rotate(-90)" text-anchor="middle">true horizontal error (m)</text>)svg", kMargin + kSize / 2);
  svg += fmt::format(R"svg(<text x="{}" y="{}">max count {}</text>)svg", kMargin + kSize + 8, kMargin + 12, most);
  svg += "</svg>\n";
  return svg;
}

int run_analyze_integrity(const IntegrityOptions& options, std::ostream& out, std::ostream& err) {
  const auto s = load_adjustment_scenario(options.scenario_path, "integrity", err);
  if (!s) return 2;
  const positioning::IntegrityParams params = control::integrity_params(s->mission());
  const std::uint64_t base = options.overrides.seed.value_or(s->simulation().seed());
  std::vector<sim::IntegritySample> samples;
  sim::IntegrityTally tally;
  long unavailable_misleading = 0;  // PL ≥ AL and error > PL: unavailable, and it would have misled
  // The estimates whose error most exceeded their level (ok or unavailable), to reproduce by seed.
  struct Exceedance {
    std::uint64_t seed;
    int round;
    sim::IntegritySample sample;
  };
  std::vector<Exceedance> exceedances;
  std::map<int, sim::IntegrityTally> by_round;  // where the unavailable estimates are
  std::map<int, std::vector<double>> levels;    // per round, every finite level
  for (int k = 0; k < options.runs; ++k) {
    sim::MissionOverrides o = options.overrides;
    o.seed = base + static_cast<std::uint64_t>(k);
    for (const sim::RoundRecord& r : sim::run_adjustment_mission(*s, o).rounds) {
      tally.add(r, params.alert_limit_m);
      if (!r.integrity.empty()) by_round[r.round].add(r, params.alert_limit_m);
      for (const sim::IntegritySample& x : r.integrity) {
        if (x.state != positioning::IntegrityState::alert) levels[r.round].push_back(x.protection_level_m);
        if (x.state == positioning::IntegrityState::unavailable && x.error_m > x.protection_level_m) ++unavailable_misleading;
        if (x.state != positioning::IntegrityState::alert && x.error_m > x.protection_level_m) exceedances.push_back({*o.seed, r.round, x});
        if (!options.plot_path.empty()) samples.push_back(x);
      }
    }
  }
  const long nominal = tally.ok - tally.misleading;
  auto median = [](std::vector<double>& v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  std::sort(exceedances.begin(), exceedances.end(), [](const Exceedance& a, const Exceedance& b) {
    return a.sample.error_m / a.sample.protection_level_m > b.sample.error_m / b.sample.protection_level_m;
  });
  constexpr std::size_t kListed = 10;
  if (exceedances.size() > kListed) exceedances.resize(kListed);
  if (options.json) {
    nlohmann::ordered_json j = integrity_json(tally, params);
    j["runs"] = options.runs;
    j["nominal"] = nominal;
    j["unavailable_misleading"] = unavailable_misleading;
    auto& rounds = j["by_round"] = nlohmann::ordered_json::array();
    for (auto& [round, t] : by_round)
      rounds.push_back({{"round", round}, {"estimates", t.estimates}, {"availability", t.availability()}, {"unavailable", t.unavailable},
                        {"alerts", t.alerts}, {"misleading", t.misleading}, {"median_protection_level_m", median(levels[round])}});
    auto& list = j["exceedances"] = nlohmann::ordered_json::array();
    for (const Exceedance& e : exceedances)
      list.push_back({{"seed", e.seed},
                      {"round", e.round},
                      {"drone", e.sample.drone},
                      {"state", positioning::to_string(e.sample.state)},
                      {"error_m", e.sample.error_m},
                      {"protection_level_m", e.sample.protection_level_m}});
    out << nlohmann::ordered_json{{"integrity", j}}.dump() << "\n";
  } else {
    out << fmt::format("scenario {}: {} runs (seeds {}..{}), integrity risk {:.0e} per estimate, alert limit {:.2f} m\n", s->mission().name(), options.runs,
                       base, base + static_cast<std::uint64_t>(options.runs) - 1, params.integrity_risk, params.alert_limit_m);
    out << fmt::format("{:<40} {:>10}\n", "Stanford region", "estimates");
    out << fmt::format("{:<40} {:>10}\n", "nominal (PE < PL ≤ AL)", nominal);
    out << fmt::format("{:<40} {:>10}\n", "misleading (PL < PE < AL)", tally.misleading - tally.hazardous);
    out << fmt::format("{:<40} {:>10}\n", "hazardously misleading (PL < AL ≤ PE)", tally.hazardous);
    out << fmt::format("{:<40} {:>10}\n", "unavailable (PL > AL, PE ≤ PL)", tally.unavailable - unavailable_misleading);
    out << fmt::format("{:<40} {:>10}\n", "unavailable and PE > PL", unavailable_misleading);
    out << fmt::format("{:<40} {:>10}\n", "alert (fault detected, not excluded)", tally.alerts);
    out << integrity_line(tally, params);
    out << fmt::format("{:>5} {:>10} {:>12} {:>11} {:>7} {:>10} {:>10}\n", "round", "estimates", "availability", "unavailable", "alerts", "misleading", "median PL");
    for (auto& [round, t] : by_round)
      out << fmt::format("{:>5} {:>10} {:>11.2f}% {:>11} {:>7} {:>10} {:>8.3f} m\n", round, t.estimates, 100.0 * t.availability(), t.unavailable, t.alerts,
                         t.misleading, median(levels[round]));
    if (!exceedances.empty()) out << fmt::format("largest error over protection level (of {} listed at most):\n", kListed);
    for (const Exceedance& e : exceedances)
      out << fmt::format("  seed {} round {} drone {}: error {:.3f} m, protection level {:.3f} m ({}), ratio {:.2f}\n", e.seed, e.round, e.sample.drone,
                         e.sample.error_m, e.sample.protection_level_m, positioning::to_string(e.sample.state), e.sample.error_m / e.sample.protection_level_m);
  }
  if (!options.plot_path.empty()) {
    std::ofstream svg(options.plot_path);
    if (!svg) {
      err << "swarmctl analyze integrity: cannot write " << options.plot_path << "\n";
      return 2;
    }
    svg << render_stanford_svg(samples, params.alert_limit_m,
                               fmt::format("Stanford diagram: {} ({} runs from seed {})", s->mission().name(), options.runs, base));
    err << "plot written to " << options.plot_path << "\n";
  }
  return static_cast<double>(tally.misleading) <= params.integrity_risk * static_cast<double>(tally.estimates) ? 0 : 1;
}

}  // namespace swarm::cli
