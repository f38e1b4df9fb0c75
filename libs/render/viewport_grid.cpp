#include "render/viewport_grid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace rvx {

int cell_size_heuristic(const std::vector<PixelRect>& rects, int width, int height) {
  double sum_side = 0.0;
  std::size_t n = 0;
  for (const auto& r : rects) {
    if (r.empty()) continue;
    sum_side += 0.5 * double((r.x1 - r.x0 + 1) + (r.y1 - r.y0 + 1));
    ++n;
  }
  const int longest = std::max(width, height);
  if (n == 0) return longest;
  const double mean_side = sum_side / double(n);
  return std::clamp(int(std::lround(mean_side)), 1, longest);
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
  // Count, prefix-sum, fill: in parallel over faces with atomic cursors, then each cell's list is
  // put in face order so the lists do not depend on thread timing.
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
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ncells, 256), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t c = range.begin(); c != range.end(); ++c)
      std::sort(entries_.begin() + cell_start_[c], entries_.begin() + cell_start_[c + 1],
                [](const Entry& a, const Entry& b) { return a.face < b.face; });
  });
}

}  // namespace rvx
