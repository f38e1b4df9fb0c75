#pragma once
// Projected bounding rectangles: a ray tests a face only when its pixel lies inside the face's
// 2D bounding rectangle in the viewport (the seed paper's first acceleration).
#include <vector>

#include "render/surface_methods.h"
#include "scene/camera.h"

namespace rvx {

// Inclusive pixel range [x0, x1] x [y0, y1]; empty when x0 > x1 or y0 > y1.
struct PixelRect {
  int x0 = 1, y0 = 1, x1 = 0, y1 = 0;
  bool empty() const { return x0 > x1 || y0 > y1; }
  bool contains(int x, int y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

// Pixels whose centre rays may meet the triangle (a, b, c), clipped to the viewport.
// Conservative: a small margin covers rounding in projection and in the hit test; under
// perspective the part of the face behind the near plane is clipped away first.
PixelRect project_triangle_rect(const View& view, const glm::dvec3& a, const glm::dvec3& b,
                                const glm::dvec3& c);

std::vector<PixelRect> project_face_rects(const View& view, const PreparedFaces& faces);

class BoundingRects {
 public:
  void prepare(const PreparedFaces& faces, const View& view) {
    faces_ = &faces;
    rects_ = project_face_rects(view, faces);
  }
  const std::vector<PixelRect>& rects() const { return rects_; }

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
  std::vector<PixelRect> rects_;
};

}  // namespace rvx
