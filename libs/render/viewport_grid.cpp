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
  width_ = std::max(view.width, 1);
  height_ = std::max(view.height, 1);
  if (cells_requested > 0) {
    // cols x rows as near the requested count as square-ish cells allow (1024 on 360 x 360:
    // 32 x 32 cells of 11.25 px, as the paper's).
    cols_ = std::clamp(int(std::lround(std::sqrt(double(cells_requested) * width_ / height_))), 1, width_);
    rows_ = std::clamp(int(std::lround(double(cells_requested) / cols_)), 1, height_);
  } else {
    const int side = cell_size_heuristic(rects_, view.width, view.height);
    cols_ = (width_ + side - 1) / side;
    rows_ = (height_ + side - 1) / side;
  }
  col_of_x_.resize(std::size_t(width_));
  row_of_y_.resize(std::size_t(height_));
  for (int x = 0; x < width_; ++x) col_of_x_[std::size_t(x)] = int(std::int64_t(x) * cols_ / width_);
  for (int y = 0; y < height_; ++y) row_of_y_[std::size_t(y)] = int(std::int64_t(y) * rows_ / height_);
  const std::size_t ncells = cell_count();
  // Count, prefix-sum, fill: in parallel over faces with atomic cursors. The order inside a cell
  // may vary from run to run; hits do not depend on it (the hit list orders by t, then face).
  std::vector<std::atomic<std::uint32_t>> counts(ncells + 1);
  for (auto& c : counts) c.store(0, std::memory_order_relaxed);
  const int cols = cols_;
  auto for_cells = [&](const PixelRect& r, auto&& fn) {
    for (int cy = cell_row(r.y0); cy <= cell_row(r.y1); ++cy)
      for (int cx = cell_col(r.x0); cx <= cell_col(r.x1); ++cx) fn(std::size_t(cy) * cols + cx);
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
