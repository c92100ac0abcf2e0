#include "bench/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace copilot::bench {
namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (const char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

// x with `decimals` digits after the point.
std::string num(double x, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, x);
  return b;
}

const char* outcome_colour(const std::string& o) {
  if (o == "success") return "#2a9d3a";
  if (o == "collision") return "#d62728";
  if (o == "never_detected") return "#7f7f7f";
  if (o == "wrong_opening") return "#e377c2";
  if (o == "stopped_blocked") return "#ff7f0e";
  if (o == "aborted_by_user") return "#1f77b4";
  if (o == "stack_fault") return "#8c564b";
  return "#bcbd22";  // timeout
}

// A vertical bar chart: labels under the bars, value on top; values in [0, vmax].
std::string bar_chart(const std::string& title, const std::vector<std::string>& labels, const std::vector<double>& values,
                      const std::vector<std::string>& notes, double vmax, const std::string& y_label, const char* colour) {
  const int W = 640, H = 260, L = 50, B = 50, T = 30;
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' role='img'><title>" << esc(title)
    << "</title><text x='" << W / 2 << "' y='18' text-anchor='middle' font-weight='bold'>" << esc(title) << "</text>";
  const int n = static_cast<int>(values.size());
  const double plot_w = W - L - 10, plot_h = H - B - T;
  s << "<line x1='" << L << "' y1='" << H - B << "' x2='" << W - 10 << "' y2='" << H - B << "' stroke='#333'/>";
  s << "<line x1='" << L << "' y1='" << T << "' x2='" << L << "' y2='" << H - B << "' stroke='#333'/>";
  for (int k = 0; k <= 4; ++k) {
    const double v = vmax * k / 4, y = H - B - plot_h * k / 4;
    s << "<text x='" << L - 4 << "' y='" << y + 4 << "' text-anchor='end' font-size='10'>" << num(v, vmax <= 1.0 ? 2 : vmax < 10.0 ? 1 : 0)
      << "</text><line x1='" << L << "' y1='" << y << "' x2='" << W - 10 << "' y2='" << y << "' stroke='#eee'/>";
  }
  s << "<text x='12' y='" << T + plot_h / 2 << "' font-size='11' transform='rotate(-90 12 " << T + plot_h / 2
    << ")' text-anchor='middle'>" << esc(y_label) << "</text>";
  for (int i = 0; i < n; ++i) {
    const double bw = plot_w / std::max(n, 1);
    const double h = vmax > 0 ? plot_h * std::clamp(values[static_cast<std::size_t>(i)] / vmax, 0.0, 1.0) : 0.0;
    const double x = L + bw * i + 1;
    s << "<rect x='" << x << "' y='" << H - B - h << "' width='" << std::max(1.0, bw - 2) << "' height='" << h << "' fill='"
      << colour << "'><title>" << esc(labels[static_cast<std::size_t>(i)]) << ": "
      << esc(notes.empty() ? num(values[static_cast<std::size_t>(i)], 0) : notes[static_cast<std::size_t>(i)]) << "</title></rect>";
    if (!notes.empty()) {
      s << "<text x='" << x + bw / 2 << "' y='" << H - B - h - 3 << "' text-anchor='middle' font-size='9'>"
        << esc(notes[static_cast<std::size_t>(i)]) << "</text>";
    }
    if (n <= 12 || i % (n / 8) == 0) {
      s << "<text x='" << x + bw / 2 << "' y='" << H - B + 14 << "' text-anchor='middle' font-size='10'>"
        << esc(labels[static_cast<std::size_t>(i)]) << "</text>";
    }
  }
  s << "</svg>";
  return s.str();
}

std::string histogram(const std::string& title, const std::vector<double>& v, double lo, double hi, int bins,
                      const std::string& unit) {
  std::vector<double> counts(static_cast<std::size_t>(bins), 0.0);
  for (const double x : v) {
    const int b = std::clamp(static_cast<int>((x - lo) / (hi - lo) * bins), 0, bins - 1);
    counts[static_cast<std::size_t>(b)] += 1.0;
  }
  std::vector<std::string> labels;
  for (int b = 0; b < bins; ++b) labels.push_back(num(lo + (hi - lo) * b / bins, 2));
  const double vmax = std::max(1.0, *std::max_element(counts.begin(), counts.end()));
  return bar_chart(title + " (" + std::to_string(v.size()) + " episodes, " + unit + ")", labels, counts, {}, vmax, "episodes",
                   "#4c78a8");
}

// The start poses in the world frame, coloured by outcome (the paper's Fig. 9).
std::string start_map(const std::vector<nlohmann::json>& results) {
  const int W = 640, H = 420;
  const double x0 = -4.0, x1 = 0.5, y0 = -2.0, y1 = 2.0;  // world: x up the page, y to the left
  const auto px = [&](double x, double y) {
    return std::pair<double, double>{20 + (y1 - y) / (y1 - y0) * (W - 40), 30 + (x1 - x) / (x1 - x0) * (H - 60)};
  };
  std::ostringstream s;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' role='img'><title>start poses by outcome</title><text x='" << W / 2
    << "' y='18' text-anchor='middle' font-weight='bold'>Start poses by outcome (door at the top, x through it)</text>";
  const auto [wl, wy] = px(0.0, 2.0);
  const auto [wr, wy2] = px(0.0, -2.0);
  s << "<line x1='" << wl << "' y1='" << wy << "' x2='" << wr << "' y2='" << wy2 << "' stroke='#555' stroke-width='6'/>";
  const auto [dl, dy] = px(0.0, 0.45);
  const auto [dr, dy2] = px(0.0, -0.45);
  s << "<line x1='" << dl << "' y1='" << dy << "' x2='" << dr << "' y2='" << dy2 << "' stroke='#9fd89f' stroke-width='6'/>";
  for (const auto& r : results) {
    const double x = r.value("start_x_m", 0.0), y = r.value("start_y_m", 0.0);
    const double yaw = r.value("start_yaw_deg", 0.0) * M_PI / 180.0;
    const auto [cx, cy] = px(x, y);
    const auto [ax, ay] = px(x + 0.25 * std::cos(yaw), y + 0.25 * std::sin(yaw));
    const std::string o = r.value("outcome", "");
    s << "<g><title>" << esc(r.value("scenario", "")) << ": " << esc(o) << "</title><line x1='" << cx << "' y1='" << cy << "' x2='" << ax
      << "' y2='" << ay << "' stroke='" << outcome_colour(o) << "'/><circle cx='" << cx << "' cy='" << cy << "' r='4' fill='"
      << outcome_colour(o) << "'/></g>";
  }
  int k = 0;
  for (const char* o : {"success", "never_detected", "wrong_opening", "collision", "timeout", "stopped_blocked", "aborted_by_user",
                        "stack_fault"}) {
    const int lx = 20 + 150 * (k % 4), ly = H - 26 + 14 * (k / 4);
    s << "<circle cx='" << lx << "' cy='" << ly - 4 << "' r='4' fill='" << outcome_colour(o) << "'/><text x='" << lx + 7 << "' y='"
      << ly << "' font-size='10'>" << o << "</text>";
    ++k;
  }
  s << "</svg>";
  return s.str();
}

std::string sweep_chart(const SweepCurve& c, bool distance) {
  std::vector<std::string> labels;
  std::vector<double> values;
  std::vector<std::string> notes;
  for (const auto& p : c.points) {
    labels.push_back(c.param + "=" + p.value);
    const double v = distance ? p.summary.median_detection_distance_m : p.summary.success_rate;
    values.push_back(v);
    notes.push_back(distance ? num(v, 2) + " m" : num(100 * v, 1) + " %");
  }
  const double vmax = distance ? std::max(0.5, *std::max_element(values.begin(), values.end()) * 1.1) : 1.0;
  return bar_chart(distance ? "Median detection distance against " + c.param : "Success against " + c.param, labels, values, notes,
                   vmax, distance ? "m" : "success", distance ? "#4c78a8" : "#2a9d3a");
}

}  // namespace

void write_report_html(const std::string& path, const std::string& title, const std::vector<nlohmann::json>& results,
                       const Summary& s, const std::vector<SweepCurve>& sweeps) {
  std::ostringstream h;
  h << "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>" << esc(title)
    << "</title><style>body{font-family:sans-serif;margin:24px;max-width:1400px}table{border-collapse:collapse}"
       "td,th{border:1px solid #ccc;padding:3px 8px;text-align:left}.charts{display:flex;flex-wrap:wrap;gap:16px}"
       ".ok{color:#2a9d3a}.bad{color:#d62728}</style></head><body>";
  h << "<h1>" << esc(title) << "</h1>";
  h << "<table id='summary'><tr><th>episodes</th><td>" << s.episodes << "</td></tr>";
  h << "<tr><th>success</th><td id='success-rate'>" << s.successes << " (" << num(100 * s.success_rate, 1) << " %, 95 % CI "
    << num(100 * s.ci_low, 1) << "&ndash;" << num(100 * s.ci_high, 1) << " %)</td></tr>";
  h << "<tr><th>collisions</th><td class='" << (s.collisions ? "bad" : "ok") << "'>" << s.collisions
    << " (pedestrians touched: " << s.pedestrian_contacts << ")</td></tr>";
  if (s.impassable) h << "<tr><th>impassable gaps offered</th><td>" << s.impassable_offered << " of " << s.impassable << "</td></tr>";
  if (s.lined_up) {
    h << "<tr><th>lined up (no icon where the user waited)</th><td>" << s.lined_up << ", " << s.lined_up_successes
      << " of them successes</td></tr>";
  }
  if (s.backed_off) {
    h << "<tr><th>backed off (the chair stuck, the user backed it off)</th><td>" << s.backed_off << ", " << s.backed_off_successes
      << " of them successes</td></tr>";
  }
  h << "<tr><th>median detection distance</th><td>" << num(s.median_detection_distance_m, 2) + " m" << "</td></tr>";
  h << "<tr><th>median traversal time</th><td>" << num(s.median_time_to_traverse_s, 1) + " s" << "</td></tr>";
  h << "<tr><th>median clearance to the frame</th><td>" << num(100 * s.median_min_clearance_m, 1) + " cm" << "</td></tr>";
  const double cpu = s.depth_s + s.stack_s + s.physics_s + s.other_s;
  h << "<tr><th>time</th><td>" << num(s.sim_time_s, 0) + " s simulated" << ", " << num(s.episode_wall_s, 0) + " s of episodes" << " ("
    << num(s.episode_wall_s > 0 ? s.sim_time_s / s.episode_wall_s : 0.0, 1) << "&times; real time per worker)";
  if (cpu > 0) {
    h << "; depth " << num(100 * s.depth_s / cpu, 0) << " %, stack " << num(100 * s.stack_s / cpu, 0) << " %, physics "
      << num(100 * s.physics_s / cpu, 0) << " %, other " << num(100 * s.other_s / cpu, 0) << " %";
  }
  h << "</td></tr></table>";

  h << "<div class='charts'>";
  // Success against door width (5 cm bins over the passable widths).
  {
    std::map<int, std::pair<int, int>> bins;  // bin -> (successes, episodes)
    for (const auto& r : results) {
      if (!r.value("passable", false)) continue;
      const int b = static_cast<int>(std::floor(r.value("clear_width_m", 0.0) / 0.05));
      auto& [k, n] = bins[b];
      ++n;
      if (r.value("outcome", "") == "success") ++k;
    }
    std::vector<std::string> labels, notes;
    std::vector<double> values;
    for (const auto& [b, kn] : bins) {
      labels.push_back(num(b * 0.05, 2));
      values.push_back(static_cast<double>(kn.first) / kn.second);
      notes.push_back(std::to_string(kn.first) + "/" + std::to_string(kn.second));
    }
    if (!values.empty()) h << bar_chart("Success against clear door width (m)", labels, values, notes, 1.0, "success", "#2a9d3a");
  }
  h << start_map(results);
  {
    std::vector<double> widths, det, trav;
    for (const auto& r : results) {
      widths.push_back(r.value("clear_width_m", 0.0));
      if (r.value("detection_distance_m", -1.0) >= 0) det.push_back(r["detection_distance_m"].get<double>());
      if (r.value("time_to_traverse_s", -1.0) >= 0) trav.push_back(r["time_to_traverse_s"].get<double>());
    }
    h << histogram("Door clear width", widths, 0.4, 1.7, 26, "m");
    h << histogram("Detection distance", det, 0.0, 4.0, 20, "m");
    h << histogram("Traversal time", trav, 0.0, 40.0, 20, "s");
  }
  for (const auto& c : sweeps) h << sweep_chart(c, false) << sweep_chart(c, true);
  h << "</div>";

  // Failure taxonomy with links to each failed episode's record.
  h << "<h2>Outcomes</h2><table id='taxonomy'><tr><th>outcome</th><th>episodes</th></tr>";
  for (int i = 0; i < sim::kOutcomeCount; ++i) {
    h << "<tr><td style='color:" << outcome_colour(sim::name(static_cast<sim::Outcome>(i))) << "'>"
      << sim::name(static_cast<sim::Outcome>(i)) << "</td><td>" << s.outcomes[static_cast<std::size_t>(i)] << "</td></tr>";
  }
  h << "</table><h2>Failed episodes</h2><table id='failures'><tr><th>scenario</th><th>outcome</th><th>what happened</th>"
       "<th>clear width</th><th>user</th><th>record</th></tr>";
  int failures = 0;
  for (const auto& r : results) {
    if (r.value("outcome", "") == "success") continue;
    ++failures;
    const std::string rec = r.value("record", "");
    h << "<tr><td>" << esc(r.value("scenario", "")) << "</td><td>" << esc(r.value("outcome", "")) << "</td><td>"
      << esc(r.value("detail", "")) << "</td><td>" << num(r.value("clear_width_m", 0.0), 3) + " m" << "</td><td>"
      << esc(r.value("user", "")) << "</td><td>";
    if (!rec.empty()) {
      h << "<a href='" << esc(rec) << "/top_down.png'>top-down</a> &middot; <a href='" << esc(rec) << "/trajectory.csv'>trajectory</a>"
        << " &middot; <a href='" << esc(rec) << "/bus.log'>bus log</a> &middot; <a href='" << esc(rec) << "/scenario.yaml'>scenario</a>";
    }
    h << "</td></tr>";
  }
  if (!failures) h << "<tr><td colspan='6'>none</td></tr>";
  h << "</table></body></html>\n";
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the report");
  out << h.str();
}

}  // namespace copilot::bench
