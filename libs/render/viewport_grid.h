#pragma once
// Viewport cells: the viewport is cut into square cells, each listing the bounding rectangles
// that overlap it; a ray tests only its cell's list (the seed paper's second acceleration).
#include <cstdint>
#include <vector>

#include "render/bounding_rects.h"

namespace rvx {

class ViewportGrid {
 public:
  // cells_requested: total number of cells (1024 = 32 x 32 on a square viewport);
  // 0 chooses the cell size from the average rectangle size (see cell_size_heuristic).
  void prepare(const PreparedFaces& faces, const View& view, int cells_requested);

  // Pixel x lies in column x * cols / width (cells of width / cols pixels, not necessarily whole);
  // tabulated per pixel column and row, so a ray pays two loads, not two divisions.
  int cell_col(int x) const { return col_of_x_[std::size_t(x)]; }
  int cell_row(int y) const { return row_of_y_[std::size_t(y)]; }
  int columns() const { return cols_; }
  int rows() const { return rows_; }
  std::size_t cell_count() const { return std::size_t(cols_) * std::size_t(rows_); }
  const std::vector<PixelRect>& rects() const { return rects_; }

  template <IntersectTest Test>
  void collect(int x, int y, const FloatRay& ray, HitList& out, GeometryCounters& counters) const {
    const std::size_t cell = std::size_t(row_of_y_[std::size_t(y)]) * std::size_t(cols_) +
                             std::size_t(col_of_x_[std::size_t(x)]);
    const std::uint32_t begin = cell_start_[cell], end = cell_start_[cell + 1];
    counters.pixel_rect_tests += end - begin;
    if (begin == end) return;
    const RayTester<Test> tester(ray);
    // The cell's rectangles are stored in its list (no indirection); the test is branch-free.
    const Entry* e = entries_.data() + begin;
    const Entry* last = entries_.data() + end;
    GeometryCounters local;  // in registers: the hit list's stores cannot alias it
    for (; e != last; ++e) {
      const bool inside = (x >= e->x0) & (x <= e->x1) & (y >= e->y0) & (y <= e->y1);
      if (inside) test_face<Test>(*faces_, e->face, tester, out, local);
    }
    counters.ray_face_tests += local.ray_face_tests;
    counters.intercepted_faces += local.intercepted_faces;
  }

 private:
  struct Entry {
    std::int16_t x0, y0, x1, y1;  // the face's pixel rectangle (viewports are at most 16384 wide)
    std::uint32_t face;
  };
  const PreparedFaces* faces_ = nullptr;
  std::vector<PixelRect> rects_;
  int width_ = 1, height_ = 1, cols_ = 1, rows_ = 1;
  std::vector<std::int32_t> col_of_x_, row_of_y_;
  std::vector<std::uint32_t> cell_start_;  // CSR: cell c lists entries_[start[c], start[c+1])
  std::vector<Entry> entries_;             // per cell in face order
};

// Cell side in pixels from the average bounding-rectangle size (w x h) and the total projected
// size of the objects (A px^2, the union of the rectangles' bounding box; the face rectangles
// cover each of its pixels k = sum(rect areas) / A times on average). It minimises the frame's
// cost model over integer sides c:
//   cost(c) = A k (w + c)(h + c) / (w h)             pixel-rectangle tests of the rays
//           + kInsertPerTest n (1 + w / c)(1 + h / c)  list insertions of the n rectangles
// With square rectangles of side s the optimum is c ~ (kInsertPerTest s)^(1/3): cells grow far
// slower than rectangles, since small cells mean short lists but many insertions.
// kInsertPerTest (one insertion costs as much as this many pixel-rectangle tests) was measured
// by sweeping cell sizes over the head meshes (564 to 1M faces, 360 to 1440 px): the side this
// gives stays within a few percent of the best one measured.
inline constexpr double kInsertPerTest = 20.0;
int cell_size_heuristic(const std::vector<PixelRect>& rects, int width, int height);

}  // namespace rvx
