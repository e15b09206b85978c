#include "success_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace graspx::experience::internal {
namespace {

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

/// A self-contained SVG line chart of success rate (0..1) against the
/// translation error (m), one polyline with markers per series.
std::string SuccessRateSvg(const std::string& title, const std::vector<Series>& series) {
  const double W = 560, H = 360, left = 64, right = 24, top = 40, bottom = 56;
  const double pw = W - left - right, ph = H - top - bottom;
  double x_max = 0;
  for (const auto& s : series) {
    for (const auto& l : s.levels) x_max = std::max(x_max, l.error);
  }
  // A "nice" axis end: 1, 2 or 5 times a power of ten, at least the largest error.
  double x_end = 0.01;
  if (x_max > 0) {
    const double p = std::pow(10.0, std::floor(std::log10(x_max)));
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
      if (m * p >= x_max * (1 - 1e-12)) {
        x_end = m * p;
        break;
      }
    }
  }
  auto X = [&](double e) { return left + pw * e / x_end; };
  auto Y = [&](double r) { return top + ph * (1.0 - r); };
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd"};
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
    << "\" viewBox=\"0 0 " << W << " " << H << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n"
    << "<text x=\"" << W / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">"
    << XmlEscape(title) << "</text>\n";
  // Grid lines and tick labels.
  for (int i = 0; i <= 4; ++i) {
    const double r = i / 4.0;
    o << "<line x1=\"" << left << "\" y1=\"" << Y(r) << "\" x2=\"" << left + pw << "\" y2=\""
      << Y(r) << "\" stroke=\"#dddddd\"/>\n"
      << "<text x=\"" << left - 6 << "\" y=\"" << Y(r) + 4 << "\" text-anchor=\"end\">" << Num(r)
      << "</text>\n";
  }
  for (int i = 0; i <= 5; ++i) {
    const double e = x_end * i / 5.0;
    o << "<line x1=\"" << X(e) << "\" y1=\"" << top << "\" x2=\"" << X(e) << "\" y2=\"" << top + ph
      << "\" stroke=\"#eeeeee\"/>\n"
      << "<text x=\"" << X(e) << "\" y=\"" << top + ph + 16 << "\" text-anchor=\"middle\">"
      << Num(std::round(e * 1e6) / 1e6) << "</text>\n";
  }
  // Axes and labels.
  o << "<line x1=\"" << left << "\" y1=\"" << top + ph << "\" x2=\"" << left + pw << "\" y2=\""
    << top + ph << "\" stroke=\"black\"/>\n"
    << "<line x1=\"" << left << "\" y1=\"" << top << "\" x2=\"" << left << "\" y2=\"" << top + ph
    << "\" stroke=\"black\"/>\n"
    << "<text x=\"" << left + pw / 2 << "\" y=\"" << H - 14
    << "\" text-anchor=\"middle\">translation error of the object pose (m)</text>\n"
    << "<text x=\"16\" y=\"" << top + ph / 2
    << "\" text-anchor=\"middle\" transform=\"rotate(-90 16 " << top + ph / 2
    << ")\">success rate (force closure)</text>\n";
  for (std::size_t s = 0; s < series.size(); ++s) {
    const char* colour = kColours[s % 5];
    std::vector<planner::LevelResult> pts = series[s].levels;
    std::stable_sort(pts.begin(), pts.end(),
                     [](const auto& a, const auto& b) { return a.error < b.error; });
    o << "<polyline class=\"series\" fill=\"none\" stroke=\"" << colour
      << "\" stroke-width=\"2\" points=\"";
    for (std::size_t i = 0; i < pts.size(); ++i) {
      o << (i ? " " : "") << X(pts[i].error) << "," << Y(pts[i].success_rate);
    }
    o << "\"/>\n";
    for (const auto& p : pts) {
      o << "<circle cx=\"" << X(p.error) << "\" cy=\"" << Y(p.success_rate)
        << "\" r=\"3.5\" fill=\"" << colour << "\"><title>error " << Num(p.error)
        << " m: " << p.successes << "/" << p.trials << "</title></circle>\n";
    }
    // Legend in the lower left corner, below curves that start high.
    const double ly = top + ph - 10 - 16.0 * (series.size() - 1 - s);
    o << "<line x1=\"" << left + 10 << "\" y1=\"" << ly - 4 << "\" x2=\"" << left + 30 << "\" y2=\""
      << ly - 4 << "\" stroke=\"" << colour << "\" stroke-width=\"2\"/>\n"
      << "<text x=\"" << left + 36 << "\" y=\"" << ly << "\">" << XmlEscape(series[s].label)
      << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace graspx::experience::internal
