#include "bench/chart_svg.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>

namespace rvx {

std::vector<std::size_t> pareto_front(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<std::size_t> order(x.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return x[a] < x[b] || (x[a] == x[b] && y[a] < y[b]);
  });
  std::vector<std::size_t> front;
  double best_y = INFINITY;
  for (std::size_t i : order)
    if (y[i] < best_y) {
      front.push_back(i);
      best_y = y[i];
    }
  return front;
}

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string marker(const ChartStyle& st, double x, double y, double r) {
  std::ostringstream o;
  const std::string fill = st.filled ? st.color : "white";
  const std::string attrs = " fill=\"" + fill + "\" stroke=\"" + st.color + "\" stroke-width=\"1.5\"";
  switch (st.shape) {
    case 1: o << "<rect x=\"" << x - r << "\" y=\"" << y - r << "\" width=\"" << 2 * r << "\" height=\"" << 2 * r << "\"" << attrs << "/>"; break;
    case 2: o << "<polygon points=\"" << x << "," << y - 1.2 * r << " " << x - 1.1 * r << "," << y + 0.8 * r << " " << x + 1.1 * r << "," << y + 0.8 * r << "\"" << attrs << "/>"; break;
    case 3: o << "<polygon points=\"" << x << "," << y - 1.3 * r << " " << x + 1.1 * r << "," << y << " " << x << "," << y + 1.3 * r << " " << x - 1.1 * r << "," << y << "\"" << attrs << "/>"; break;
    case 4: o << "<polygon points=\"" << x << "," << y + 1.2 * r << " " << x - 1.1 * r << "," << y - 0.8 * r << " " << x + 1.1 * r << "," << y - 0.8 * r << "\"" << attrs << "/>"; break;
    case 5: {
      o << "<polygon points=\"";
      for (int k = 0; k < 6; ++k)
        o << x + 1.15 * r * std::cos(k * 1.0471975511965976) << "," << y + 1.15 * r * std::sin(k * 1.0471975511965976) << " ";
      o << "\"" << attrs << "/>";
      break;
    }
    case 6:
      o << "<path d=\"M" << x - r << "," << y - r << "L" << x + r << "," << y + r << "M" << x - r << "," << y + r << "L"
        << x + r << "," << y - r << "\" fill=\"none\" stroke=\"" << st.color << "\" stroke-width=\"2.5\"/>";
      break;
    case 7: {  // a five-pointed star
      o << "<polygon points=\"";
      for (int k = 0; k < 10; ++k) {
        const double rr = (k % 2 ? 0.55 : 1.35) * r, a = -1.5707963267948966 + k * 0.6283185307179586;
        o << x + rr * std::cos(a) << "," << y + rr * std::sin(a) << " ";
      }
      o << "\"" << attrs << "/>";
      break;
    }
    default: o << "<circle cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\"" << attrs << "/>"; break;
  }
  return o.str();
}

// The ticks of the log axis [10^a, 10^b] at 1, 2 and 5 per decade: fn(value, first of its decade).
template <class Fn>
void log_ticks(double a, double b, Fn&& fn) {
  for (double d = std::floor(a); d <= b + 1e-9; ++d)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, d);
      if (std::log10(v) < a - 1e-9) continue;
      if (std::log10(v) > b + 1e-9) break;
      fn(v, m == 1);
    }
}

// Log-axis range [10^a, 10^b] covering [lo, hi], snapped outward to 1, 2 or 5 times a power of 10.
void log_range(double lo, double hi, double& a, double& b) {
  lo = std::max(lo, 1e-12);
  hi = std::max(hi, lo * 1.0001);
  auto snap = [](double v, bool down) {
    const double e = std::floor(std::log10(v));
    const double m = v / std::pow(10.0, e);
    double k;
    if (down) k = m >= 5 ? 5 : m >= 2 ? 2 : 1;
    else k = m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10;
    return std::log10(k) + e;
  };
  a = snap(lo, true);
  b = snap(hi, false);
  if (b - a < 0.3) b = a + 0.3;
}
std::string tick_text(double v) {
  std::ostringstream o;
  if (v >= 1 && v < 1e6) o << std::fixed << std::setprecision(0) << v;
  else o << v;
  return o.str();
}

void draw_panel(std::ostringstream& o, const ChartPanel& p, double ox, double oy, double w, double h) {
  const double ml = 80, mr = 20, mt = 40, mb = 60;
  const double pw = w - ml - mr, ph = h - mt - mb;
  double xmin = INFINITY, xmax = 0, ymin = INFINITY, ymax = 0;
  for (const auto& pt : p.points) {
    if (pt.x > 0) xmin = std::min(xmin, pt.x), xmax = std::max(xmax, pt.x);
    if (pt.y > 0) ymin = std::min(ymin, pt.y), ymax = std::max(ymax, pt.y);
  }
  if (!(xmin < INFINITY)) xmin = 0.1, xmax = 1;
  if (!(ymin < INFINITY)) ymin = 0.1, ymax = 1;
  double xa, xb, ya, yb;
  // Some room beyond the data so markers and their labels stay inside the frame.
  log_range(xmin / 1.1, xmax * 1.3, xa, xb);
  log_range(ymin / 1.1, ymax * 1.1, ya, yb);
  auto X = [&](double v) { return ox + ml + (std::log10(std::max(v, 1e-12)) - xa) / (xb - xa) * pw; };
  auto Y = [&](double v) { return oy + mt + ph - (std::log10(std::max(v, 1e-12)) - ya) / (yb - ya) * ph; };
  o << "<text x=\"" << ox + ml + pw / 2 << "\" y=\"" << oy + 24 << "\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\">" << esc(p.title) << "</text>\n";
  o << "<rect x=\"" << ox + ml << "\" y=\"" << oy + mt << "\" width=\"" << pw << "\" height=\"" << ph << "\" fill=\"none\" stroke=\"#333\"/>\n";
  // Grid and ticks at 1, 2, 5 per decade.
  log_ticks(xa, xb, [&](double v, bool decade) {
    const double x = X(v);
    o << "<line x1=\"" << x << "\" y1=\"" << oy + mt << "\" x2=\"" << x << "\" y2=\"" << oy + mt + ph << "\" stroke=\"" << (decade ? "#bbb" : "#e4e4e4") << "\"/>";
    o << "<text x=\"" << x << "\" y=\"" << oy + mt + ph + 16 << "\" text-anchor=\"middle\" font-size=\"11\">" << tick_text(v) << "</text>\n";
  });
  log_ticks(ya, yb, [&](double v, bool decade) {
    const double y = Y(v);
    o << "<line x1=\"" << ox + ml << "\" y1=\"" << y << "\" x2=\"" << ox + ml + pw << "\" y2=\"" << y << "\" stroke=\"" << (decade ? "#ccc" : "#eee") << "\"/>";
    o << "<text x=\"" << ox + ml - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\" font-size=\"11\">" << tick_text(v) << "</text>\n";
  });
  o << "<text x=\"" << ox + ml + pw / 2 << "\" y=\"" << oy + h - 18 << "\" text-anchor=\"middle\" font-size=\"13\">" << esc(p.x_label) << "</text>\n";
  o << "<text transform=\"translate(" << ox + 22 << "," << oy + mt + ph / 2 << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"13\">" << esc(p.y_label) << "</text>\n";
  if (p.pareto) {
    std::vector<double> xs, ys;
    for (const auto& pt : p.points) xs.push_back(pt.x), ys.push_back(pt.y);
    const auto front = pareto_front(xs, ys);
    o << "<polyline fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\" stroke-dasharray=\"6,3\" points=\"";
    for (std::size_t i = 0; i < front.size(); ++i) {
      // Staircase: the front is the best time reachable at each error.
      if (i > 0) o << X(p.points[front[i]].x) << "," << Y(p.points[front[i - 1]].y) << " ";
      o << X(p.points[front[i]].x) << "," << Y(p.points[front[i]].y) << " ";
    }
    o << "\"/>\n";
    for (std::size_t i : front)
      o << "<circle cx=\"" << X(p.points[i].x) << "\" cy=\"" << Y(p.points[i].y) << "\" r=\"9\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"1.5\"/>\n";
  }
  for (const auto& pt : p.points) {
    const double x = X(pt.x), y = Y(pt.y);
    o << marker(pt.style, x, y, 4.5) << "<text x=\"" << x + 7 << "\" y=\"" << y + 3 << "\" font-size=\"8\" fill=\"#444\">" << esc(pt.label) << "</text>\n";
  }
}

}  // namespace

std::string chart_to_svg(const Chart& c) {
  const int cols = std::max(1, c.columns);
  const int rows = int((c.panels.size() + cols - 1) / cols);
  const double header = 40 + 16.0 * double(c.notes.size());
  const double legend_h = 30 + 18.0 * double((c.legend.size() + 3) / 4);
  const double W = cols * c.panel_width, H = header + rows * c.panel_height + legend_h;
  std::ostringstream o;
  o.precision(6);
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W
    << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H << "\" font-family=\"sans-serif\">\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<text x=\"" << W / 2 << "\" y=\"26\" text-anchor=\"middle\" font-size=\"18\" font-weight=\"bold\">" << esc(c.title) << "</text>\n";
  for (std::size_t i = 0; i < c.notes.size(); ++i)
    o << "<text x=\"20\" y=\"" << 48 + 16 * i << "\" font-size=\"12\">" << esc(c.notes[i]) << "</text>\n";
  for (std::size_t i = 0; i < c.panels.size(); ++i)
    draw_panel(o, c.panels[i], double(i % cols) * c.panel_width, header + double(i / cols) * c.panel_height,
               c.panel_width, c.panel_height);
  const double ly = header + rows * c.panel_height + 10;
  o << "<text x=\"20\" y=\"" << ly + 8 << "\" font-size=\"13\" font-weight=\"bold\">Legend</text>\n";
  for (std::size_t i = 0; i < c.legend.size(); ++i) {
    const double x = 100 + double(i % 4) * (W - 120) / 4, y = ly + 8 + 18.0 * double(i / 4);
    const auto& e = c.legend[i];
    if (e.line)
      o << "<line x1=\"" << x - 10 << "\" y1=\"" << y - 4 << "\" x2=\"" << x + 10 << "\" y2=\"" << y - 4 << "\" stroke=\"" << e.style.color << "\" stroke-width=\"2\" stroke-dasharray=\"6,3\"/>";
    else
      o << marker(e.style, x, y - 4, 4.5);
    o << "<text x=\"" << x + 14 << "\" y=\"" << y << "\" font-size=\"12\">" << esc(e.text) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

}  // namespace rvx
