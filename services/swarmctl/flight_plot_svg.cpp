#include "flight_plot_svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarm::cli {
namespace {

constexpr double kW = 1200, kH = 560, kPanel = 460, kTop = 70;
constexpr const char* kPid = "#1f77b4";
constexpr const char* kNone = "#d62728";
constexpr const char* kManoeuvre = "#f08c00";

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string hue(std::size_t k) { return fmt::format("hsl({:.0f},55%,45%)", std::fmod(static_cast<double>(k) * 137.508, 360.0)); }

}  // namespace

std::string render_flight_svg(const sim::FlightResult& pid, const sim::FlightResult& none, int leader, const std::string& title) {
  std::string svg = fmt::format(R"(<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}" font-family="DejaVu Sans, sans-serif">)", kW, kH);
  svg += fmt::format(R"(<rect width="{}" height="{}" fill="#ffffff"/>)", kW, kH);
  svg += fmt::format(R"(<text x="30" y="30" font-size="18" fill="#222">{}</text>)", escape(title));
  svg += fmt::format(R"(<text x="30" y="52" font-size="13" fill="#444">RMS over the flight: {:.3f} m with PID, {:.3f} m without correction; {} emissions</text>)",
                     pid.rms_error_m, none.rms_error_m, pid.emissions_total);

  // Left: ground tracks, equal axes.
  const double x0 = 30, y0 = kTop;
  svg += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="#f7f7f7" stroke="#ccc"/>)", x0, y0, kPanel, kPanel);
  double lo_x = std::numeric_limits<double>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  for (const auto& [id, t] : pid.tracks)
    for (const auto& p : t) {
      lo_x = std::min(lo_x, p.x()), hi_x = std::max(hi_x, p.x());
      lo_y = std::min(lo_y, p.y()), hi_y = std::max(hi_y, p.y());
    }
  const double span = std::max({hi_x - lo_x, hi_y - lo_y, 1.0}) * 1.08;
  const double cx = 0.5 * (lo_x + hi_x), cy = 0.5 * (lo_y + hi_y);
  auto px = [&](double v) { return x0 + kPanel / 2 + (v - cx) / span * kPanel; };
  auto py = [&](double v) { return y0 + kPanel / 2 - (v - cy) / span * kPanel; };
  std::size_t k = 0;
  for (const auto& [id, t] : pid.tracks) {
    std::string pts;
    const std::size_t stride = std::max<std::size_t>(1, t.size() / 600);
    for (std::size_t i = 0; i < t.size(); i += stride) pts += fmt::format("{:.1f},{:.1f} ", px(t[i].x()), py(t[i].y()));
    svg += fmt::format(R"(<polyline points="{}" fill="none" stroke="{}" stroke-width="{}"/>)", pts, id == leader ? "#222" : hue(k), id == leader ? 2 : 1);
    ++k;
  }
  // The leader's manoeuvres: where each leg starts.
  if (const auto l = pid.tracks.find(leader); l != pid.tracks.end() && !pid.samples.empty()) {
    const double dt = pid.samples.front().t_s;
    for (std::size_t leg = 1; leg < pid.legs.size(); ++leg) {
      const auto i = static_cast<std::size_t>(std::lround(pid.legs[leg].start_s / dt)) - 1;
      if (i >= l->second.size()) continue;
      svg += fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="5" fill="{}"/><text x="{:.1f}" y="{:.1f}" font-size="12" fill="#222">leg {}</text>)",
                         px(l->second[i].x()), py(l->second[i].y()), kManoeuvre, px(l->second[i].x()) + 7, py(l->second[i].y()) - 7, leg + 1);
    }
  }
  svg += fmt::format(R"(<text x="{}" y="{}" font-size="12" fill="#444">true ground tracks with PID (leader black; {:.0f} m across)</text>)", x0,
                     y0 + kPanel + 18, span);

  // Right: RMS error over time, log scale.
  const double gx = 560, gw = 610, gy = kTop, gh = kPanel;
  svg += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="#f7f7f7" stroke="#ccc"/>)", gx, gy, gw, gh);
  double t_end = 1.0, e_lo = 1e9, e_hi = 1e-9;
  for (const auto* r : {&pid, &none})
    for (const auto& s : r->samples) {
      t_end = std::max(t_end, s.t_s);
      e_lo = std::min(e_lo, std::max(s.rms_slot_error_m, 1e-3));
      e_hi = std::max(e_hi, s.rms_slot_error_m);
    }
  const double l0 = std::floor(std::log10(std::min(e_lo, pid.settle_threshold_m))), l1 = std::ceil(std::log10(std::max(e_hi, pid.settle_threshold_m)));
  auto tx = [&](double t) { return gx + t / t_end * gw; };
  auto ey = [&](double e) { return gy + gh - (std::log10(std::max(e, 1e-3)) - l0) / std::max(l1 - l0, 1.0) * gh; };
  for (double d = l0; d <= l1; d += 1) {
    svg += fmt::format(R"(<line x1="{}" y1="{:.1f}" x2="{}" y2="{:.1f}" stroke="#ddd"/>)", gx, ey(std::pow(10, d)), gx + gw, ey(std::pow(10, d)));
    svg += fmt::format(R"(<text x="{}" y="{:.1f}" font-size="11" fill="#444" text-anchor="end">{:g} m</text>)", gx - 4, ey(std::pow(10, d)) + 4, std::pow(10, d));
  }
  for (std::size_t leg = 0; leg < pid.legs.size(); ++leg) {
    const double x = tx(pid.legs[leg].start_s);
    svg += fmt::format(R"(<line x1="{0:.1f}" y1="{1}" x2="{0:.1f}" y2="{2}" stroke="{3}" stroke-dasharray="4,3"/>)", x, gy, gy + gh, kManoeuvre);
    svg += fmt::format(R"(<text x="{:.1f}" y="{}" font-size="11" fill="#222">{:.0f} m/s {:+.1f}°/s</text>)", x + 3, gy + 14 + 13 * static_cast<double>(leg % 2),
                       pid.legs[leg].speed_mps, pid.legs[leg].turn_rate_deg_s);
  }
  svg += fmt::format(R"(<line x1="{}" y1="{:.1f}" x2="{}" y2="{:.1f}" stroke="#2ca02c" stroke-dasharray="6,4"/>)", gx, ey(pid.settle_threshold_m), gx + gw,
                     ey(pid.settle_threshold_m));
  for (const auto& [r, c] : {std::pair{&none, kNone}, {&pid, kPid}}) {
    std::string pts;
    for (const auto& s : r->samples) pts += fmt::format("{:.1f},{:.1f} ", tx(s.t_s), ey(s.rms_slot_error_m));
    svg += fmt::format(R"(<polyline points="{}" fill="none" stroke="{}" stroke-width="1.5"/>)", pts, c);
  }
  svg += fmt::format(R"(<text x="{}" y="{}" font-size="12" fill="{}">RMS slot error, PID</text>)", gx, gy + gh + 18, kPid);
  svg += fmt::format(R"(<text x="{}" y="{}" font-size="12" fill="{}">no correction</text>)", gx + 150, gy + gh + 18, kNone);
  svg += fmt::format(R"(<text x="{}" y="{}" font-size="12" fill="#2ca02c">settled: {:.2f} m</text>)", gx + 270, gy + gh + 18, pid.settle_threshold_m);
  svg += fmt::format(R"(<text x="{}" y="{}" font-size="12" fill="#444">time {:.0f} s</text>)", gx + gw - 80, gy + gh + 18, t_end);
  svg += "</svg>\n";
  return svg;
}

}  // namespace swarm::cli
