#pragma once
// Projected bounding rectangles: a ray tests a face only when its pixel lies inside the face's
// 2D bounding rectangle in the viewport (the seed paper's first acceleration).
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "render/pixel_rect.h"
#include "render/surface/ray_tester.h"
#include "scene/camera.h"

namespace rvx {

// A face's rectangle as the methods store it, one per face per frame: 8 bytes (viewports are at
// most 16384 px a side), half a PixelRect's memory traffic at a million faces.
struct FaceRect {
  std::int16_t x0 = 1, y0 = 1, x1 = 0, y1 = 0;
  FaceRect() = default;
  FaceRect(int x0_, int y0_, int x1_, int y1_)
      : x0(std::int16_t(x0_)), y0(std::int16_t(y0_)), x1(std::int16_t(x1_)), y1(std::int16_t(y1_)) {}
  FaceRect(const PixelRect& r) : FaceRect(r.x0, r.y0, r.x1, r.y1) {}  // NOLINT: same range
  bool empty() const { return x0 > x1 || y0 > y1; }
  bool contains(int x, int y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

// Exact integer sums over the non-empty face rectangles of a frame (for the cell-size heuristic):
// being integers, partial sums merged in any grouping give the same totals.
struct FaceRectSums {
  std::uint64_t n = 0, w = 0, h = 0, area = 0;
  PixelRect all{INT_MAX, INT_MAX, INT_MIN, INT_MIN};  // union of the rectangles
  // The grid adds only its compacted non-empty rectangles (at a million faces about half are
  // empty, in no predictable order: a branch or selects per face cost more than the rest of the
  // rectangle's work).
  void add(const FaceRect& r) {
    if (r.empty()) return;
    const std::uint64_t rw = std::uint64_t(r.x1 - r.x0 + 1), rh = std::uint64_t(r.y1 - r.y0 + 1);
    w += rw;
    h += rh;
    area += rw * rh;
    ++n;
    all.x0 = std::min(all.x0, int(r.x0));
    all.y0 = std::min(all.y0, int(r.y0));
    all.x1 = std::max(all.x1, int(r.x1));
    all.y1 = std::max(all.y1, int(r.y1));
  }
  void merge(const FaceRectSums& o);
};

// Pixels whose centre rays may meet the triangle (a, b, c), clipped to the viewport.
// Conservative: a small margin covers rounding in projection and in the hit test; under
// perspective the part of the face behind the near plane is clipped away first.
PixelRect project_triangle_rect(const View& view, const glm::dvec3& a, const glm::dvec3& b,
                                const glm::dvec3& c);

// Face rectangles of one frame from vertices projected once each. The vertices are projected to
// float (rounding under 1/2000 px on the largest viewport, far inside the rectangles' margin);
// a vertex nearer than the clip plane (perspective) or beyond float range is marked NaN (both
// coordinates), and its faces take project_triangle_rect's exact path.
class FaceRectProjector {
 public:
  // Projects every vertex (in parallel) into `projected`, kept by the caller across frames so a
  // million-vertex mesh does not fault in fresh memory every frame.
  FaceRectProjector(const View& view, const PreparedFaces& faces, std::vector<glm::vec2>& projected);

  // The rectangle of face f: the pixel-centre range of its projected vertices, widened by the
  // margin and clipped to the viewport.
  FaceRect rect(std::size_t f) const {
    FaceRect r;
    store_rect(f, &r);
    return r;
  }

  // rect(f) written to *out; returns whether it is non-empty (decided in the vector registers:
  // the grid keeps only non-empty ones, and reading the fields back cost more than the test).
  bool store_rect(std::size_t f, FaceRect* out) const {
    // Three plain loads (a uvec3 copy went through the stack).
    const std::uint32_t* vi = &vertex_index_[f].x;
    const glm::uvec3 t(vi[0], vi[1], vi[2]);
#if defined(__SSE2__)
    // Lanes (x, y, -x, -y): one min over the three vertices gives (lo x, lo y, -hi x, -hi y), and
    // the same ceil gives x0, y0 and -x1, -y1 (floor(v) = -ceil(-v)).
    auto load = [&](std::uint32_t v) {
      // __m64 may alias the floats; a double load would not.
      const __m128 p = _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(projected_ + v));
      return _mm_xor_ps(_mm_movelh_ps(p, p), sign_hi_);
    };
    const __m128 a = load(t.x), b = load(t.y), c = load(t.z);
    // Vertices that cannot be projected are NaN (see the constructor); a sum of NaN is NaN.
    const __m128 sum = _mm_add_ps(_mm_add_ps(a, b), c);
    if (_mm_movemask_ps(_mm_cmpunord_ps(sum, sum))) {
      *out = exact_rect(t);
      return !out->empty();
    }
    const __m128 lo = _mm_min_ps(_mm_min_ps(a, b), c);
    const __m128 u = _mm_add_ps(_mm_min_ps(_mm_max_ps(lo, clamp_lo_), clamp_hi_), offset_);
    __m128i i = _mm_cvttps_epi32(u);  // exact: |u| < 2^15
    i = _mm_sub_epi32(i, _mm_castps_si128(_mm_cmplt_ps(_mm_cvtepi32_ps(i), u)));  // ceil
    __m128i s = _mm_max_epi16(_mm_packs_epi32(i, i), clip_lo_);  // x0 >= 0, -x1 >= -(w - 1)
    // Empty when x0 + (-x1) > 0 or y0 + (-y1) > 0 (sums within +-16388: no overflow).
    const __m128i span = _mm_add_epi16(s, _mm_shufflelo_epi16(s, _MM_SHUFFLE(1, 0, 3, 2)));
    const bool empty = (_mm_movemask_epi8(_mm_cmpgt_epi16(span, _mm_setzero_si128())) & 0xf) != 0;
    s = _mm_sub_epi16(_mm_xor_si128(s, negate_hi_), negate_hi_);  // -(-x1) = x1
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out), s);
    return !empty;
#else
    const glm::vec2 a = projected_[t.x], b = projected_[t.y], c = projected_[t.z];
    if (std::isnan(a.x + b.x + c.x)) {  // a vertex that cannot be projected
      *out = exact_rect(t);
      return !out->empty();
    }
    const float lo[4] = {std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y}), std::min({-a.x, -b.x, -c.x}),
                         std::min({-a.y, -b.y, -c.y})};
    int r[4];
    for (int k = 0; k < 4; ++k) {
      const float u = std::min(std::max(lo[k], clamp_lo_[k]), clamp_hi_[k]) + offset_[k];
      const int i = int(u);
      r[k] = std::max(i + (float(i) < u), clip_lo_[k]);
    }
    *out = FaceRect(r[0], r[1], -r[2], -r[3]);
    return !out->empty();
#endif
  }

 private:
  FaceRect exact_rect(const glm::uvec3& t) const;

  const View* view_;
  const PreparedFaces* faces_;
  const glm::uvec3* vertex_index_;  // faces_->vertex_index, held directly (read once per face)
  const glm::vec2* projected_;
#if defined(__SSE2__)
  __m128 sign_hi_, clamp_lo_, clamp_hi_, offset_;
  __m128i clip_lo_, negate_hi_;
#else
  float clamp_lo_[4], clamp_hi_[4], offset_[4];
  int clip_lo_[4];
#endif
};

class BoundingRects {
 public:
  void prepare(const PreparedFaces& faces, const View& view);
  const std::vector<FaceRect>& rects() const { return rects_; }

  template <IntersectTest Test>
  void collect_row(int x0, int y, int n, const FloatRay* rays, HitList* out, GeometryCounters& counters) const {
    collect_each<Test>(*this, x0, y, n, rays, out, counters);
  }

  template <IntersectTest Test>
  void collect(int x, int y, const FloatRay& ray, HitList& out, GeometryCounters& counters) const {
    const RayTester<Test> tester(ray);
    const std::uint32_t n = std::uint32_t(rects_.size());
    counters.pixel_rect_tests += n;
    GeometryCounters local;
    for (std::uint32_t f = 0; f < n; ++f)
      if (rects_[f].contains(x, y)) test_face<Test>(*faces_, f, tester, out, local);
    counters.ray_face_tests += local.ray_face_tests;
    counters.intercepted_faces += local.intercepted_faces;
  }

 private:
  const PreparedFaces* faces_ = nullptr;
  std::vector<FaceRect> rects_;
  std::vector<glm::vec2> projected_;  // reused across frames
};

}  // namespace rvx
