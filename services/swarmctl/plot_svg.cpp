#include "plot_svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace swarm::cli {
namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2", "#7f7f7f",
                                    "#bcbd22"};

struct Box {
  double x0, y0, x1, y1;
};

}  // namespace

std::string render_mission_svg(const sim::MissionResult& m) {
  const double W = 1120, H = 560, map_size = 500, mx = 30, my = 40;
  // Bounds over the slots and every position of every round.
  Box b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()};
  auto grow = [&](const Eigen::Vector2d& p) {
    b.x0 = std::min(b.x0, p.x());
    b.y0 = std::min(b.y0, p.y());
    b.x1 = std::max(b.x1, p.x());
    b.y1 = std::max(b.y1, p.y());
  };
  for (const auto& s : m.formation.slots()) grow(s.position);
  for (const auto& r : m.rounds)
    for (const auto& [id, p] : r.positions) grow(p);
  const double span = std::max(b.x1 - b.x0, b.y1 - b.y0) * 1.15 + 1e-9;
  const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
  auto px = [&](double x) { return mx + (x - cx) / span * map_size + map_size / 2; };
  auto py = [&](double y) { return my + map_size / 2 - (y - cy) / span * map_size; };  // y up

  std::string svg = fmt::format(
      R"(<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" font-family="Helvetica, Arial, sans-serif">)"
      "\n<rect width=\"100%\" height=\"100%\" fill=\"#fcfcfc\"/>\n",
      W, H, W, H);
  svg += fmt::format(R"(<text x="{}" y="24" font-size="16" font-weight="bold">{} — {} ({} policy, {} estimation)</text>)"
                     "\n",
                     mx, m.scenario, m.formation.describe(), m.policy, m.estimation);
  svg += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="white" stroke="#ccc"/>)"
                     "\n",
                     mx, my, map_size, map_size);

  // Slots.
  for (const auto& s : m.formation.slots()) {
    const double x = px(s.position.x()), y = py(s.position.y());
    svg += fmt::format(R"(<path d="M{} {}h10M{} {}v10" stroke="#999" stroke-width="1.2"/>)"
                       "\n",
                       x - 5, y, x, y - 5);
    svg += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-size="10" fill="#777">FY{:02d}</text>)"
                       "\n",
                       x + 6, y - 6, s.id);
  }
  // Trajectories, initial (hollow) and final (filled) positions.
  std::set<int> emitted;
  for (const auto& r : m.rounds) emitted.insert(r.emitters.begin(), r.emitters.end());
  int colour = 0;
  for (const auto& [id, p0] : m.rounds.front().positions) {
    const char* c = kPalette[colour++ % 10];
    std::string path;
    for (const auto& r : m.rounds) {
      const auto it = r.positions.find(id);
      if (it == r.positions.end()) continue;
      path += fmt::format("{}{:.2f} {:.2f}", path.empty() ? "M" : " L", px(it->second.x()), py(it->second.y()));
    }
    svg += fmt::format(R"(<path d="{}" fill="none" stroke="{}" stroke-width="1.6" stroke-opacity="0.8"/>)"
                       "\n",
                       path, c);
    svg += fmt::format(R"(<circle cx="{:.2f}" cy="{:.2f}" r="4" fill="white" stroke="{}" stroke-width="1.5"/>)"
                       "\n",
                       px(p0.x()), py(p0.y()), c);
    const auto& pf = m.rounds.back().positions.at(id);
    svg += fmt::format(R"(<circle cx="{:.2f}" cy="{:.2f}" r="3.2" fill="{}"/>)"
                       "\n",
                       px(pf.x()), py(pf.y()), c);
    if (emitted.count(id))
      svg += fmt::format(R"(<circle cx="{:.2f}" cy="{:.2f}" r="7" fill="none" stroke="#f0a500" stroke-width="1.3" stroke-dasharray="2 2"/>)"
                         "\n",
                         px(pf.x()), py(pf.y()));
  }
  svg += fmt::format(R"(<text x="{}" y="{}" font-size="11" fill="#555">+ slot   ○ initial   ● final   dashed ring: emitted at least once   scale: {:.1f} m across</text>)"
                     "\n",
                     mx, my + map_size + 16, span);

  // Error per round, log scale.
  const double gx = 600, gy = my, gw = 490, gh = 420;
  svg += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="white" stroke="#ccc"/>)"
                     "\n",
                     gx, gy, gw, gh);
  double lo = 1e300, hi = 1e-300;
  for (const auto& r : m.rounds) {
    for (double v : {r.score.max_slot_error_m, r.score.rms_slot_error_m}) {
      const double c = std::max(v, 1e-12);
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
  }
  const double dlo = std::floor(std::log10(lo)), dhi = std::ceil(std::log10(hi)) + (std::log10(hi) == std::ceil(std::log10(hi)) ? 1 : 0);
  const int n = static_cast<int>(m.rounds.size());
  auto gxr = [&](int k) { return gx + 40 + (n > 1 ? k * (gw - 60) / (n - 1) : (gw - 60) / 2); };
  auto gyv = [&](double v) { return gy + gh - 30 - (std::log10(std::max(v, 1e-12)) - dlo) / std::max(dhi - dlo, 1.0) * (gh - 50); };
  for (int d = static_cast<int>(dlo); d <= static_cast<int>(dhi); ++d) {
    const double y = gyv(std::pow(10.0, d));
    svg += fmt::format(R"(<line x1="{}" y1="{:.1f}" x2="{}" y2="{:.1f}" stroke="#eee"/><text x="{}" y="{:.1f}" font-size="10" fill="#666" text-anchor="end">1e{}</text>)"
                       "\n",
                       gx + 40, y, gx + gw - 20, y, gx + 36, y + 3, d);
  }
  for (int k = 0; k < n; ++k)
    svg += fmt::format(R"(<text x="{:.1f}" y="{}" font-size="10" fill="#666" text-anchor="middle">{}</text>)"
                       "\n",
                       gxr(k), gy + gh - 14, m.rounds[k].round);
  auto series = [&](auto get, const char* stroke, const char* label, double ly) {
    std::string path;
    for (int k = 0; k < n; ++k) path += fmt::format("{}{:.2f} {:.2f}", k ? " L" : "M", gxr(k), gyv(get(m.rounds[k])));
    svg += fmt::format(R"(<path d="{}" fill="none" stroke="{}" stroke-width="2"/>)"
                       "\n",
                       path, stroke);
    for (int k = 0; k < n; ++k)
      svg += fmt::format(R"(<circle cx="{:.2f}" cy="{:.2f}" r="3" fill="{}"/>)"
                         "\n",
                         gxr(k), gyv(get(m.rounds[k])), stroke);
    svg += fmt::format(R"(<rect x="{}" y="{}" width="14" height="3" fill="{}"/><text x="{}" y="{}" font-size="11">{}</text>)"
                       "\n",
                       gx + gw - 170, ly, stroke, gx + gw - 150, ly + 4, label);
  };
  series([](const sim::RoundRecord& r) { return r.score.max_slot_error_m; }, "#d62728", "max slot error (m)", gy + 14);
  series([](const sim::RoundRecord& r) { return r.score.rms_slot_error_m; }, "#1f77b4", "rms slot error (m)", gy + 30);
  svg += fmt::format(R"(<text x="{}" y="{}" font-size="12" text-anchor="middle">round (emitters per round: origin + {})</text>)"
                     "\n",
                     gx + gw / 2, gy + gh + 4,
                     m.rounds.size() > 1 ? static_cast<int>(m.rounds[1].emitters.size()) - 1 : 0);
  // Emitters of each round, listed under the curve.
  double ty = gy + gh + 24;
  for (std::size_t k = 1; k < m.rounds.size() && k <= 8; ++k) {
    std::string e;
    for (int id : m.rounds[k].emitters) e += fmt::format("{}FY{:02d}", e.empty() ? "" : " ", id);
    svg += fmt::format(R"(<text x="{}" y="{}" font-size="10" fill="#555">round {}: {}</text>)"
                       "\n",
                       gx + static_cast<double>((k - 1) % 2) * 245, ty + static_cast<double>((k - 1) / 2) * 13, m.rounds[k].round, e);
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace swarm::cli
