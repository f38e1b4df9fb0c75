#pragma once
// Brute force: every ray tests every face.
#include "render/surface/ray_tester.h"

namespace rvx {

class BruteForce {
 public:
  void prepare(const PreparedFaces& faces) { faces_ = &faces; }

  template <IntersectTest Test>
  void collect_row(int x0, int y, int n, const FloatRay* rays, HitList* out, GeometryCounters& counters) const {
    collect_each<Test>(*this, x0, y, n, rays, out, counters);
  }

  template <IntersectTest Test>
  void collect(int /*x*/, int /*y*/, const FloatRay& ray, HitList& out,
               GeometryCounters& counters) const {
    const RayTester<Test> tester(ray);
    const std::uint32_t n = std::uint32_t(faces_->size());
    GeometryCounters local;
    for (std::uint32_t f = 0; f < n; ++f) test_face<Test>(*faces_, f, tester, out, local);
    counters.ray_face_tests += local.ray_face_tests;
    counters.intercepted_faces += local.intercepted_faces;
  }

 private:
  const PreparedFaces* faces_ = nullptr;
};

}  // namespace rvx
