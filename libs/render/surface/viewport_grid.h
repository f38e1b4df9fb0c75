#pragma once
// Viewport cells: the viewport is cut into square cells, each listing the bounding rectangles
// that overlap it; a ray tests only its cell's list (the seed paper's second acceleration).
#include <cstdint>
#include <vector>

#include "render/surface/bounding_rects.h"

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

  // The rays of n neighbouring pixels (x0 + i, y), each one's hits into out[i]. The rectangle
  // tests of as many rays as the candidate buffer surely holds go first, gathering each ray's
  // candidate faces (branch-free); then all their face data is prefetched at once, then tested.
  // At a million faces the face data is mostly not in cache (each face is met by a ray or two
  // per frame), so these misses overlap instead of each waiting on its own.
  template <IntersectTest Test>
  void collect_row(int x0, int y, int n, const FloatRay* rays, HitList* out, GeometryCounters& counters) const {
    const std::size_t row = std::size_t(row_of_y_[std::size_t(y)]) * std::size_t(cols_);
    std::uint32_t candidates[kRowCandidates];
    int first[kMaxRow + 1];
    GeometryCounters local;
    for (int r0 = 0; r0 < n;) {
      int m = 0, r = r0;
      for (; r < n && r - r0 < kMaxRow; ++r) {
        const int x = x0 + r;
        const std::size_t cell = row + std::size_t(col_of_x_[std::size_t(x)]);
        const std::uint32_t begin = cell_start_[cell], end = cell_start_[cell + 1];
        if (m + int(end - begin) > kRowCandidates) break;
        local.pixel_rect_tests += end - begin;
        first[r - r0] = m;
        const PixelKey key(x, y);
        for (const Entry *e = entries_.data() + begin, *last = entries_.data() + end; e != last; ++e) {
          candidates[m] = e->face;
          m += e->holds(key);
        }
      }
      first[r - r0] = m;
      if (r == r0) {  // this ray's list alone may overflow the buffer: on its own
        collect<Test>(x0 + r, y, rays[r], out[r], local);
        ++r0;
        continue;
      }
      for (int i = 0; i < m; ++i) RayTester<Test>::prefetch(*faces_, candidates[i]);
      for (int k = r0; k < r; ++k) {
        const RayTester<Test> tester(rays[k]);
        test_faces<Test>(*faces_, candidates + first[k - r0], first[k - r0 + 1] - first[k - r0], tester, out[k], local);
      }
      r0 = r;
    }
    counters.pixel_rect_tests += local.pixel_rect_tests;
    counters.ray_face_tests += local.ray_face_tests;
    counters.intercepted_faces += local.intercepted_faces;
  }

  template <IntersectTest Test>
  void collect(int x, int y, const FloatRay& ray, HitList& out, GeometryCounters& counters) const {
    const std::size_t cell = std::size_t(row_of_y_[std::size_t(y)]) * std::size_t(cols_) +
                             std::size_t(col_of_x_[std::size_t(x)]);
    const std::uint32_t begin = cell_start_[cell], end = cell_start_[cell + 1];
    counters.pixel_rect_tests += end - begin;
    if (begin == end) return;
    const RayTester<Test> tester(ray);
    // Two steps per batch: the rectangle tests (branch-free) gather the faces whose rectangle
    // holds the pixel, and their data is prefetched; then those faces are tested. Neighbouring
    // rays share little face data at a million faces, and tested one by one each face load
    // waited for memory on its own.
    const Entry* e = entries_.data() + begin;
    const Entry* last = entries_.data() + end;
    GeometryCounters local;  // in registers: the hit list's stores cannot alias it
    std::uint32_t batch[kBatch];
    int n = 0;
    auto test_batch = [&] {
      for (int i = 0; i < n; ++i) tester.prefetch(*faces_, batch[i]);
      test_faces<Test>(*faces_, batch, n, tester, out, local);
      n = 0;
    };
    const PixelKey key(x, y);
    for (; e != last; ++e) {
      batch[n] = e->face;
      n += e->holds(key);
      if (n == kBatch) test_batch();
    }
    test_batch();
    counters.ray_face_tests += local.ray_face_tests;
    counters.intercepted_faces += local.intercepted_faces;
  }

  // The faces whose rectangles overlap the pixels `r` (inside the viewport), each once, into
  // out[0, cap); returns how many, or -1 when there are more than cap. Image-space refinement
  // (caster.cpp) asks it whether a block's corner rays meet every face that could lie in it.
  int faces_overlapping(const PixelRect& r, std::uint32_t* out, int cap) const;

 private:
  static constexpr int kBatch = 32;
  static constexpr int kMaxRow = 64;            // rays gathered at once by collect_row
  static constexpr int kRowCandidates = 2048;  // their candidate faces
  // A pixel as Entry::holds compares it: (x, y, -x, -y).
  struct PixelKey {
#if defined(__SSE2__)
    __m128i v;
    PixelKey(int x, int y) : v(_mm_setr_epi16(std::int16_t(x), std::int16_t(y), std::int16_t(-x), std::int16_t(-y), 0, 0, 0, 0)) {}
#else
    int x, y;
    PixelKey(int x_, int y_) : x(x_), y(y_) {}
#endif
  };
  // A cell's list entry: the face's rectangle stored as (x0, y0, -x1, -y1), so "the pixel lies
  // inside" is one comparison of four lanes (rect <= key in every lane), branch-free; it is the
  // innermost test of the grid, run for every rectangle in the ray's cell.
  struct Entry {
    std::int16_t x0, y0, neg_x1, neg_y1;
    std::uint32_t face;
    Entry() = default;
    Entry(const FaceRect& r, std::uint32_t f)
        : x0(r.x0), y0(r.y0), neg_x1(std::int16_t(-r.x1)), neg_y1(std::int16_t(-r.y1)), face(f) {}
    bool holds(const PixelKey& p) const {
#if defined(__SSE2__)
      const __m128i r = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(this));  // upper lanes 0
      return _mm_movemask_epi8(_mm_cmpgt_epi16(r, p.v)) == 0;
#else
      return (x0 <= p.x) & (y0 <= p.y) & (neg_x1 <= -p.x) & (neg_y1 <= -p.y);
#endif
    }
  };
  struct LiveFace {
    FaceRect rect;
    std::uint32_t face;
  };
  const PreparedFaces* faces_ = nullptr;
  // Per-frame buffers, kept so later frames reuse their memory.
  std::vector<glm::vec2> projected_;         // the vertices, see FaceRectProjector
  std::vector<LiveFace> live_;               // per face chunk: its faces with a non-empty rectangle
  std::vector<std::size_t> live_count_;      // per face chunk
  std::vector<std::uint32_t> chunk_cursor_;  // per face chunk and cell: count, then write cursor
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
// kInsertPerTest (one insertion costs as much as this many pixel-rectangle tests) comes from
// sweeping cell sizes over the head meshes (564 to 1M faces, 360 to 1440 px): the side it gives
// stays within a few percent of the best side of the sweep.
inline constexpr double kInsertPerTest = 20.0;
int cell_size_heuristic(const std::vector<FaceRect>& rects, int width, int height);

}  // namespace rvx
