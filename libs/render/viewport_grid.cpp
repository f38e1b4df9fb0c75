#include "render/viewport_grid.h"

#include <algorithm>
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
  // Two passes (count, fill) so the lists are one flat array in face order.
  cell_start_.assign(ncells + 1, 0);
  for (const auto& r : rects_) {
    if (r.empty()) continue;
    for (int cy = r.y0 / cell_px_; cy <= r.y1 / cell_px_; ++cy)
      for (int cx = r.x0 / cell_px_; cx <= r.x1 / cell_px_; ++cx)
        ++cell_start_[std::size_t(cy) * cols_ + cx + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_faces_.resize(cell_start_[ncells]);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::uint32_t f = 0; f < rects_.size(); ++f) {
    const auto& r = rects_[f];
    if (r.empty()) continue;
    for (int cy = r.y0 / cell_px_; cy <= r.y1 / cell_px_; ++cy)
      for (int cx = r.x0 / cell_px_; cx <= r.x1 / cell_px_; ++cx)
        cell_faces_[fill[std::size_t(cy) * cols_ + cx]++] = f;
  }
}

}  // namespace rvx
