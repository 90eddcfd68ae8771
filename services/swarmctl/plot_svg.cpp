#include "plot_svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace swarm::cli {
namespace {

constexpr double kW = 1200;               // picture width
constexpr double kMargin = 30;
constexpr double kFloor = 1e-15;          // log scale: noise-free runs converge to ~1e-13 m
constexpr const char* kEmitter = "#f08c00";
constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#17becf", "#e377c2", "#7f7f7f", "#bcbd22",
                                    "#393b79"};

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Ten distinct colours, then hues around the wheel (golden angle) for larger swarms.
std::string colour(int k) {
  if (k < 10) return kPalette[k];
  return fmt::format("hsl({:.0f},62%,42%)", std::fmod(k * 137.508, 360.0));
}

// Each drone's colour, in the order of the initial positions (the map and the snapshots agree).
std::map<int, std::string> colours_of(const sim::MissionResult& m) {
  std::map<int, std::string> out;
  int k = 0;
  for (const auto& [id, p] : m.rounds.front().positions) out[id] = colour(k++);
  return out;
}

// Square bounds of the slots and every position of every round, with a margin.
struct View {
  double cx = 0, cy = 0, span = 1;
  // Maps formation coordinates (y up) into a square of side `size` at (x0, y0).
  [[nodiscard]] double x(double v, double x0, double size) const { return x0 + size / 2 + (v - cx) / span * size; }
  [[nodiscard]] double y(double v, double y0, double size) const { return y0 + size / 2 - (v - cy) / span * size; }
};

View view_of(const sim::MissionResult& m) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  auto grow = [&](const Eigen::Vector2d& p) {
    if (!p.allFinite()) return;
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  };
  for (const auto& s : m.formation.slots()) grow(s.position);
  for (const auto& r : m.rounds)
    for (const auto& [id, p] : r.positions) grow(p);
  View v;
  if (!(x1 >= x0)) return v;
  v.cx = 0.5 * (x0 + x1);
  v.cy = 0.5 * (y0 + y1);
  v.span = std::max({x1 - x0, y1 - y0, 1.0}) * 1.18;
  return v;
}

std::string format_m(double v) {
  if (v < 1e-3) return fmt::format("{:.1e} m", v);
  if (v < 10) return fmt::format("{:.3g} m", v);
  return fmt::format("{:.1f} m", v);
}

// The rounds shown as snapshots: all of them up to 16, else 16 spread evenly (first and last kept).
std::vector<std::size_t> snapshot_rounds(std::size_t n) {
  constexpr std::size_t kMax = 16;
  std::vector<std::size_t> out;
  if (n <= kMax) {
    for (std::size_t k = 0; k < n; ++k) out.push_back(k);
    return out;
  }
  for (std::size_t k = 0; k < kMax; ++k) out.push_back(static_cast<std::size_t>(std::lround(static_cast<double>(k) * static_cast<double>(n - 1) / static_cast<double>(kMax - 1))));
  return out;
}

class Svg {
 public:
  std::string text;
  void add(const std::string& element) { (text += element) += '\n'; }
  void label(double x, double y, const std::string& s, int size = 11, const char* fill = "#444", const char* anchor = "start",
             const char* weight = "normal") {
    add(fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-size="{}" fill="{}" text-anchor="{}" font-weight="{}">{}</text>)", x, y, size, fill, anchor,
                    weight, escape(s)));
  }
  void panel(double x, double y, double w, double h, const std::string& title) {
    add(fmt::format(R"(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" rx="6" fill="#ffffff" stroke="#d9dde3"/>)", x, y, w, h));
    label(x + 12, y + 20, title, 13, "#222", "start", "bold");
  }
  void slot(double x, double y, double r, const char* stroke = "#9aa3ad") {
    add(fmt::format(R"(<path d="M{:.1f} {:.1f}h{:.1f}M{:.1f} {:.1f}v{:.1f}" stroke="{}" stroke-width="1.2"/>)", x - r, y, 2 * r, x, y - r, 2 * r, stroke));
  }
  void emitter_mark(double x, double y, double r) {
    add(fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="{:.1f}" fill="none" stroke="{}" stroke-width="2"/>)", x, y, r, kEmitter));
  }
};

void draw_map(Svg& svg, const sim::MissionResult& m, const View& v, double x0, double y0, double size) {
  svg.panel(x0, y0, size, size + 54, "Trajectories over the slots");
  const double px0 = x0, py0 = y0 + 28, ps = size;  // plot square under the title
  const auto& slots = m.formation.slots();
  const bool labels = slots.size() <= 24;
  for (const auto& s : slots) {
    svg.slot(v.x(s.position.x(), px0, ps), v.y(s.position.y(), py0, ps), 6);
    if (labels) svg.label(v.x(s.position.x(), px0, ps) + 7, v.y(s.position.y(), py0, ps) - 6, fmt::format("FY{:02d}", s.id), 9, "#8a939c");
  }
  // Where each round's emitters stood when they emitted (the previous round's positions).
  for (std::size_t k = 1; k < m.rounds.size(); ++k)
    for (int id : m.rounds[k].emitters)
      if (const auto it = m.rounds[k - 1].positions.find(id); it != m.rounds[k - 1].positions.end())
        svg.emitter_mark(v.x(it->second.x(), px0, ps), v.y(it->second.y(), py0, ps), 7.5);
  const auto colours = colours_of(m);
  for (const auto& [id, p0] : m.rounds.front().positions) {
    const std::string& col = colours.at(id);
    std::string path;
    for (const auto& r : m.rounds)
      if (const auto it = r.positions.find(id); it != r.positions.end())
        path += fmt::format("{}{:.2f} {:.2f}", path.empty() ? "M" : " L", v.x(it->second.x(), px0, ps), v.y(it->second.y(), py0, ps));
    svg.add(fmt::format(R"(<path d="{}" fill="none" stroke="{}" stroke-width="1.8" stroke-linejoin="round" stroke-opacity="0.85"/>)", path, col));
    svg.add(fmt::format(R"(<circle cx="{:.2f}" cy="{:.2f}" r="4.2" fill="#fff" stroke="{}" stroke-width="1.6"/>)", v.x(p0.x(), px0, ps), v.y(p0.y(), py0, ps), col));
    const auto last = m.rounds.back().positions.find(id);
    if (last != m.rounds.back().positions.end())
      svg.add(fmt::format(R"(<circle cx="{:.2f}" cy="{:.2f}" r="3.4" fill="{}"/>)", v.x(last->second.x(), px0, ps), v.y(last->second.y(), py0, ps), col));
  }
  // Legend and scale bar.
  const double ly = py0 + size + 16;
  svg.slot(x0 + 18, ly - 4, 5);
  svg.label(x0 + 28, ly, "slot", 10);
  svg.add(fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="4" fill="#fff" stroke="#555" stroke-width="1.4"/>)", x0 + 70, ly - 4));
  svg.label(x0 + 78, ly, "initial", 10);
  svg.add(fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="3.4" fill="#555"/>)", x0 + 130, ly - 4));
  svg.label(x0 + 138, ly, "final", 10);
  svg.emitter_mark(x0 + 184, ly - 4, 5.5);
  svg.label(x0 + 194, ly, "emitted from here", 10);
  const double metres = std::pow(10.0, std::floor(std::log10(v.span / 4)));
  const double bar = metres / v.span * ps;
  svg.add(fmt::format(R"(<path d="M{:.1f} {:.1f}h{:.1f}" stroke="#333" stroke-width="2"/>)", x0 + size - 20 - bar, ly - 4, bar));
  svg.label(x0 + size - 20 - bar / 2, ly - 9, format_m(metres), 10, "#333", "middle");
}

void draw_errors(Svg& svg, const sim::MissionResult& m, double x0, double y0, double w, double h) {
  svg.panel(x0, y0, w, h, "Slot error per round (true positions, log scale)");
  const double gx = x0 + 62, gy = y0 + 56, gw = w - 84, gh = h - 96;
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (const auto& r : m.rounds)
    for (double e : {r.score.max_slot_error_m, r.score.rms_slot_error_m, r.round > 0 ? r.max_estimated_error_m : r.score.rms_slot_error_m}) {
      const double c = std::max(e, kFloor);
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
  const int dlo = static_cast<int>(std::floor(std::log10(lo))), dhi = std::max(dlo + 1, static_cast<int>(std::ceil(std::log10(hi))));
  const int n = static_cast<int>(m.rounds.size());
  auto X = [&](int k) { return gx + (n > 1 ? k * gw / (n - 1) : gw / 2); };
  auto Y = [&](double e) { return gy + gh - (std::log10(std::max(e, kFloor)) - dlo) / (dhi - dlo) * gh; };
  const int step = std::max(1, (dhi - dlo + 7) / 8);
  for (int d = dlo; d <= dhi; d += step) {
    svg.add(fmt::format(R"(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="#edf0f3"/>)", gx, Y(std::pow(10.0, d)), gx + gw, Y(std::pow(10.0, d))));
    svg.label(gx - 8, Y(std::pow(10.0, d)) + 3.5, fmt::format("1e{}", d), 10, "#68717a", "end");
  }
  const int xstep = std::max(1, n / 12);
  for (int k = 0; k < n; k += xstep) svg.label(X(k), gy + gh + 16, std::to_string(m.rounds[k].round), 10, "#68717a", "middle");
  svg.label(gx + gw / 2, gy + gh + 32, "round", 11, "#444", "middle");
  svg.add(fmt::format(R"svg(<text transform="translate({:.1f} {:.1f}) rotate(-90)" font-size="11" fill="#444" text-anchor="middle">metres</text>)svg", x0 + 16,
                      gy + gh / 2));
  if (m.converged) {
    const double cx = X(n - 1);
    svg.add(fmt::format(R"(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="#2b8a3e" stroke-dasharray="4 3"/>)", cx, gy, cx, gy + gh));
    svg.label(cx - 5, gy + gh - 6, "converged", 10, "#2b8a3e", "end");
  }
  struct Series {
    double (*get)(const sim::RoundRecord&);
    const char* stroke;
    const char* dash;
    const char* name;
    double legend_width;
  };
  const Series series[] = {
      {[](const sim::RoundRecord& r) { return r.score.max_slot_error_m; }, "#d6336c", "", "max slot error", 120},
      {[](const sim::RoundRecord& r) { return r.score.rms_slot_error_m; }, "#1c7ed6", "", "rms slot error", 120},
      {[](const sim::RoundRecord& r) { return r.max_estimated_error_m; }, "#868e96", "5 4", "the controller's own estimate (max), before its move", 0},
  };
  double lx = x0 + 14;
  for (const auto& s : series) {
    std::string path;
    for (int k = 0; k < n; ++k) {
      if (k == 0 && s.get == series[2].get) continue;  // no estimate before round 1
      path += fmt::format("{}{:.2f} {:.2f}", path.empty() ? "M" : " L", X(k), Y(s.get(m.rounds[k])));
    }
    svg.add(fmt::format(R"(<path d="{}" fill="none" stroke="{}" stroke-width="2" stroke-dasharray="{}"/>)", path, s.stroke, s.dash));
    if (!*s.dash)
      for (int k = 0; k < n; ++k)
        svg.add(fmt::format(R"(<circle cx="{:.2f}" cy="{:.2f}" r="3" fill="{}"/>)", X(k), Y(s.get(m.rounds[k])), s.stroke));
    svg.add(fmt::format(R"(<path d="M{:.1f} {:.1f}h18" stroke="{}" stroke-width="2.5" stroke-dasharray="{}"/>)", lx, y0 + 36, s.stroke, s.dash));
    svg.label(lx + 24, y0 + 40, s.name, 10, "#444");
    lx += s.legend_width;
  }
}

void draw_emitters(Svg& svg, const sim::MissionResult& m, double x0, double y0, double w, double h) {
  svg.panel(x0, y0, w, h, "Emitters of each round (everyone else stays silent)");
  const auto& slots = m.formation.slots();
  const int n = static_cast<int>(m.rounds.size());
  const double gx = x0 + 62, gy = y0 + 34, gw = w - 84, gh = h - 56;
  auto X = [&](int k) { return gx + (n > 1 ? k * gw / (n - 1) : gw / 2); };
  if (slots.size() <= 24) {
    const double row = gh / static_cast<double>(slots.size());
    for (std::size_t d = 0; d < slots.size(); ++d) {
      const double y = gy + (static_cast<double>(d) + 0.5) * row;
      svg.label(gx - 8, y + 3.5, fmt::format("FY{:02d}", slots[d].id), 9, "#68717a", "end");
      svg.add(fmt::format(R"(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="#f1f3f5"/>)", gx, y, gx + gw, y));
      for (int k = 1; k < n; ++k)
        if (std::count(m.rounds[k].emitters.begin(), m.rounds[k].emitters.end(), slots[d].id))
          svg.add(fmt::format(R"(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" rx="2" fill="{}"/>)", X(k) - 5, y - row * 0.36, 10.0,
                              row * 0.72, kEmitter));
    }
  } else {  // many drones: how many emitted
    for (int k = 1; k < n; ++k) {
      const double e = static_cast<double>(m.rounds[k].emitters.size());
      svg.add(fmt::format(R"(<rect x="{:.1f}" y="{:.1f}" width="8" height="{:.1f}" fill="{}"/>)", X(k) - 4, gy + gh - e * 8, e * 8, kEmitter));
    }
  }
  const int xstep = std::max(1, n / 12);
  for (int k = 0; k < n; k += xstep) svg.label(X(k), gy + gh + 14, std::to_string(m.rounds[k].round), 10, "#68717a", "middle");
}

// Small errors on a large formation vanish at snapshot size: displacements from the slots are drawn
// magnified (1, 2, 5, 10, ... times) so that the largest one spans about a twentieth of the view.
double magnification(const sim::MissionResult& m, const View& v) {
  double worst = 0;
  for (const auto& r : m.rounds) worst = std::max(worst, r.score.max_slot_error_m);
  if (!(worst > 0)) return 1;
  const double want = 0.05 * v.span / worst;
  double k = 1;
  for (double decade = 1; decade < 1e6; decade *= 10)
    for (double f : {1.0, 2.0, 5.0})
      if (f * decade <= want) k = f * decade;
  return k;
}

void draw_snapshots(Svg& svg, const sim::MissionResult& m, const View& v, double y0, double cell, double gap, int per_row) {
  const auto shown = snapshot_rounds(m.rounds.size());
  const double k = magnification(m, v);
  std::map<int, Eigen::Vector2d> slot_of;
  for (const auto& s : m.formation.slots()) slot_of[s.id] = s.position;
  auto shown_at = [&](int id, const Eigen::Vector2d& p) {  // where a drone is drawn: its slot plus k times its displacement
    const auto it = slot_of.find(id);
    return it == slot_of.end() ? p : Eigen::Vector2d(it->second + k * (p - it->second));
  };
  svg.label(kMargin, y0 - 10,
            k > 1 ? fmt::format("Formation after each round: drones (dots) against their slots (crosses), emitters ringed; displacements from the slots ×{:g}", k)
                  : "Formation after each round: drones (dots) against their slots (crosses), emitters ringed",
            13, "#222", "start", "bold");
  const auto colours = colours_of(m);
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const sim::RoundRecord& r = m.rounds[shown[i]];
    const double x = kMargin + static_cast<double>(i % per_row) * (cell + gap), y = y0 + static_cast<double>(i / per_row) * (cell + 44);
    svg.add(fmt::format(R"(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" rx="5" fill="#fff" stroke="#d9dde3"/>)", x, y, cell, cell));
    for (const auto& s : m.formation.slots()) {
      const double sx = v.x(s.position.x(), x, cell), sy = v.y(s.position.y(), y, cell);
      svg.slot(sx, sy, 3.5, "#b8c0c8");
      if (const auto it = r.positions.find(s.id); it != r.positions.end()) {
        const Eigen::Vector2d p = shown_at(s.id, it->second);
        svg.add(fmt::format(R"(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="#d6336c" stroke-opacity="0.6"/>)", sx, sy, v.x(p.x(), x, cell),
                            v.y(p.y(), y, cell)));
      }
    }
    // Emitters stood at the previous round's positions when they emitted.
    if (shown[i] > 0)
      for (int id : r.emitters)
        if (const auto it = m.rounds[shown[i] - 1].positions.find(id); it != m.rounds[shown[i] - 1].positions.end()) {
          const Eigen::Vector2d p = shown_at(id, it->second);
          svg.emitter_mark(v.x(p.x(), x, cell), v.y(p.y(), y, cell), 5);
        }
    for (const auto& [id, pos] : r.positions) {
      const Eigen::Vector2d p = shown_at(id, pos);
      svg.add(fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="2.6" fill="{}"/>)", v.x(p.x(), x, cell), v.y(p.y(), y, cell),
                          colours.count(id) ? colours.at(id) : "#555"));
    }
    svg.label(x + 4, y + cell + 15, r.round == 0 ? "initial" : fmt::format("round {}", r.round), 11, "#222", "start", "bold");
    svg.label(x + 4, y + cell + 29, fmt::format("max {}", format_m(r.score.max_slot_error_m)), 10, "#68717a");
  }
}

}  // namespace

std::string render_mission_svg(const sim::MissionResult& m, const std::string& source) {
  if (m.rounds.empty()) return {};
  const View v = view_of(m);
  constexpr int per_row = 8;
  const double gap = 14, cell = (kW - 2 * kMargin - (per_row - 1) * gap) / per_row;
  const auto shown = snapshot_rounds(m.rounds.size());
  const int rows = static_cast<int>((shown.size() + per_row - 1) / per_row);
  const double snap_y = 716;
  const double H = snap_y + rows * (cell + 44) + 10;

  Svg svg;
  svg.add(fmt::format(R"(<svg xmlns="http://www.w3.org/2000/svg" width="{:.0f}" height="{:.0f}" viewBox="0 0 {:.0f} {:.0f}" )"
                      R"(font-family="Inter, 'Helvetica Neue', Helvetica, Arial, sans-serif">)",
                      kW, H, kW, H));
  svg.add(R"(<rect width="100%" height="100%" fill="#f6f7f9"/>)");
  const sim::RoundRecord& last = m.rounds.back();
  svg.label(kMargin, 36, m.scenario, 22, "#111", "start", "bold");
  svg.label(kMargin, 58,
            fmt::format("{} · {} drones · {} emitter policy, {} estimation · {} in {} rounds, {} emissions · final max slot error {}",
                        m.formation.describe(), m.formation.slots().size(), m.policy, m.estimation, m.converged ? "converged" : "not converged",
                        last.round, last.emissions_total, format_m(last.score.max_slot_error_m)),
            13, "#495057");
  if (!source.empty()) svg.label(kMargin, 76, source, 11, "#868e96");

  draw_map(svg, m, v, kMargin, 92, 536);
  draw_errors(svg, m, 600, 92, 570, 330);
  draw_emitters(svg, m, 600, 436, 570, 246);
  draw_snapshots(svg, m, v, snap_y, cell, gap, per_row);
  svg.add("</svg>");
  return svg.text;
}

}  // namespace swarm::cli
