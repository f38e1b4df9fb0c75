#pragma once
// Viewport cells: the viewport is cut into square cells, each listing the bounding rectangles
// that overlap it; a ray tests only its cell's list (the seed paper's second acceleration).
#include <vector>

#include "render/bounding_rects.h"

namespace rvx {

class ViewportGrid {
 public:
  // cells_requested: total number of cells (e.g. 1024 = 32 x 32 on a square viewport);
  // 0 chooses the cell size from the average rectangle size (see cell_size_heuristic).
  void prepare(const PreparedFaces& faces, const View& view, int cells_requested);

  int cell_size_px() const { return cell_px_; }
  std::size_t cell_count() const { return std::size_t(cols_) * std::size_t(rows_); }
  const std::vector<PixelRect>& rects() const { return rects_; }

  template <IntersectTest Test>
  void collect(int x, int y, const FloatRay& ray, HitList& out, GeometryCounters& counters) const {
    const std::size_t cell = std::size_t(y / cell_px_) * std::size_t(cols_) + std::size_t(x / cell_px_);
    const std::uint32_t begin = cell_start_[cell], end = cell_start_[cell + 1];
    counters.pixel_rect_tests += end - begin;
    if (begin == end) return;
    const RayTester<Test> tester(ray);
    for (std::uint32_t i = begin; i < end; ++i) {
      const std::uint32_t f = cell_faces_[i];
      if (rects_[f].contains(x, y)) test_face<Test>(*faces_, f, tester, out, counters);
    }
  }

 private:
  const PreparedFaces* faces_ = nullptr;
  std::vector<PixelRect> rects_;
  int cell_px_ = 1, cols_ = 1, rows_ = 1;
  std::vector<std::uint32_t> cell_start_;  // CSR: cell c lists cell_faces_[start[c], start[c+1])
  std::vector<std::uint32_t> cell_faces_;
};

// Cell side in pixels from the rectangles: about the mean rectangle side, so that a rectangle
// overlaps few cells and a cell holds few rectangles that miss its pixels.
int cell_size_heuristic(const std::vector<PixelRect>& rects, int width, int height);

}  // namespace rvx
