#include "render/viewport_grid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace rvx {

int cell_size_heuristic(const std::vector<PixelRect>& rects, int width, int height) {
  // Mean rectangle size, summed rectangle area and the objects' projected area (the pixels
  // inside the union bounding rectangle of all face rectangles: the rays that can meet a face).
  double sum_w = 0.0, sum_h = 0.0, sum_area = 0.0;
  std::size_t n = 0;
  PixelRect all;
  for (const auto& r : rects) {
    if (r.empty()) continue;
    const double w = r.x1 - r.x0 + 1, h = r.y1 - r.y0 + 1;
    sum_w += w;
    sum_h += h;
    sum_area += w * h;
    if (n == 0) all = r;
    all = {std::min(all.x0, r.x0), std::min(all.y0, r.y0), std::max(all.x1, r.x1), std::max(all.y1, r.y1)};
    ++n;
  }
  const int longest = std::max(width, height);
  if (n == 0) return longest;
  const double w = sum_w / double(n), h = sum_h / double(n);
  const double object_area = double(all.x1 - all.x0 + 1) * double(all.y1 - all.y0 + 1);
  const double depth = sum_area / object_area;  // rectangles over a pixel, on average
  // Frame cost of cell side c: every ray over the objects scans its cell's list, which holds the
  // rectangles overlapping the cell, about depth * (w + c)(h + c) / (w h); building the lists
  // inserts each rectangle into (1 + w / c)(1 + h / c) cells, each insertion costing
  // kInsertPerTest pixel-rectangle tests (measured on this caster).
  auto cost = [&](double c) {
    return object_area * depth * (w + c) * (h + c) / (w * h) +
           kInsertPerTest * double(n) * (1.0 + w / c) * (1.0 + h / c);
  };
  int best = 1;
  for (int c = 2; c <= longest; ++c) {
    if (cost(c) < cost(best)) best = c;
    if (double(c) > 4.0 * std::max(w, h) + 8.0) break;  // the cost only grows beyond
  }
  return best;
}

void ViewportGrid::prepare(const PreparedFaces& faces, const View& view, int cells_requested) {
  faces_ = &faces;
  rects_ = project_face_rects(view, faces);
  if (cells_requested > 0) {
    const double side = std::sqrt(double(view.width) * double(view.height) / cells_requested);
    cell_px_ = std::max(1, int(std::ceil(side - 1e-9)));
  } else {
    cell_px_ = cell_size_heuristic(rects_, view.width, view.height);
  }
  cols_ = (view.width + cell_px_ - 1) / cell_px_;
  rows_ = (view.height + cell_px_ - 1) / cell_px_;
  const std::size_t ncells = cell_count();
  // Count, prefix-sum, fill: in parallel over faces with atomic cursors. The order inside a cell
  // may vary from run to run; hits do not depend on it (the hit list orders by t, then face).
  std::vector<std::atomic<std::uint32_t>> counts(ncells + 1);
  for (auto& c : counts) c.store(0, std::memory_order_relaxed);
  const int cp = cell_px_, cols = cols_;
  auto for_cells = [&](const PixelRect& r, auto&& fn) {
    for (int cy = r.y0 / cp; cy <= r.y1 / cp; ++cy)
      for (int cx = r.x0 / cp; cx <= r.x1 / cp; ++cx) fn(std::size_t(cy) * cols + cx);
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rects_.size(), 4096), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t f = range.begin(); f != range.end(); ++f)
      if (!rects_[f].empty()) for_cells(rects_[f], [&](std::size_t c) { counts[c + 1].fetch_add(1, std::memory_order_relaxed); });
  });
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] = cell_start_[c] + counts[c + 1].load(std::memory_order_relaxed);
  for (std::size_t c = 0; c < ncells; ++c) counts[c].store(cell_start_[c], std::memory_order_relaxed);
  entries_.resize(cell_start_[ncells]);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rects_.size(), 4096), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t f = range.begin(); f != range.end(); ++f) {
      const PixelRect& r = rects_[f];
      if (r.empty()) continue;
      const Entry e{std::int16_t(r.x0), std::int16_t(r.y0), std::int16_t(r.x1), std::int16_t(r.y1), std::uint32_t(f)};
      for_cells(r, [&](std::size_t c) { entries_[counts[c].fetch_add(1, std::memory_order_relaxed)] = e; });
    }
  });
}

}  // namespace rvx
