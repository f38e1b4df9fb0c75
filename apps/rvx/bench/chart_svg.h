#pragma once
// A small scatter-chart writer: panels of labelled points on log axes, a Pareto front per panel,
// a legend; plain SVG text, no plotting library.
#include <string>
#include <vector>

namespace rvx {

// Indices of the points no other point beats in both x and y (smaller is better in both),
// sorted by x.
std::vector<std::size_t> pareto_front(const std::vector<double>& x, const std::vector<double>& y);

struct ChartStyle {
  std::string color = "#1f77b4";
  bool filled = true;
  int shape = 0;  // 0 circle, 1 square, 2 triangle, 3 diamond, 4 triangle down, 5 hexagon, 6 cross, 7 star
};

struct ChartPoint {
  double x = 0.0, y = 0.0;
  std::string label;
  ChartStyle style;
};

struct ChartPanel {
  std::string title, x_label, y_label;
  std::vector<ChartPoint> points;
  bool pareto = true;  // draw the front of minimal x and y
};

struct LegendEntry {
  std::string text;
  ChartStyle style;
  bool line = false;  // a line sample instead of a marker
};

struct Chart {
  std::string title;
  std::vector<std::string> notes;  // lines of text under the title
  std::vector<ChartPanel> panels;  // laid out in `columns`
  int columns = 2;
  std::vector<LegendEntry> legend;
  int panel_width = 820, panel_height = 620;
};

std::string chart_to_svg(const Chart& chart);

}  // namespace rvx
