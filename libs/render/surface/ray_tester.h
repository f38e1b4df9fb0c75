#pragma once
// What every surface method does per candidate face: the ray-triangle test chosen at compile
// time (per-ray constants built once per ray), the counters, the insertion into the hit list.
#include <cstdint>

#include "render/surface/hits.h"
#include "render/surface/intersect.h"
#include "render/surface/methods.h"
#include "render/surface/prepared_faces.h"

namespace rvx {

// Per-ray state of a ray-triangle test, built once per ray by the methods' collect().
template <IntersectTest Test>
struct RayTester;

template <>
struct RayTester<IntersectTest::badouel> {
  FloatRay ray;
  explicit RayTester(const FloatRay& r) : ray(r) {}
  bool hit(const PreparedFaces& faces, std::uint32_t f, float& t) const {
    return intersect_badouel(faces.faces[f], ray, t);
  }
  // The face data hit() reads (a face may straddle two cache lines).
  static void prefetch(const PreparedFaces& faces, std::uint32_t f) {
    const BadouelFace* p = faces.faces.data() + f;
    __builtin_prefetch(p);
    __builtin_prefetch(reinterpret_cast<const char*>(p + 1) - 1);
  }
};

template <>
struct RayTester<IntersectTest::watertight> {
  WatertightRay ray;
  explicit RayTester(const FloatRay& r) : ray(make_watertight_ray(r)) {}
  bool hit(const PreparedFaces& faces, std::uint32_t f, float& t) const {
    const glm::vec3* v = &faces.world_positions[3 * std::size_t(f)];
    return intersect_watertight(ray, v[0], v[1], v[2], t);
  }
  static void prefetch(const PreparedFaces& faces, std::uint32_t f) {
    const glm::vec3* v = faces.world_positions.data() + 3 * std::size_t(f);
    __builtin_prefetch(v);
    __builtin_prefetch(reinterpret_cast<const char*>(v + 3) - 1);
  }
};

// collect_row for methods whose neighbouring rays share nothing: one ray after the other.
template <IntersectTest Test, class Method>
void collect_each(const Method& method, int x0, int y, int n, const FloatRay* rays, HitList* out,
                  GeometryCounters& counters) {
  for (int i = 0; i < n; ++i) method.template collect<Test>(x0 + i, y, rays[i], out[i], counters);
}

// One face test, the same for all methods.
template <IntersectTest Test>
inline void test_face(const PreparedFaces& faces, std::uint32_t f, const RayTester<Test>& tester,
                      HitList& out, GeometryCounters& counters) {
  ++counters.ray_face_tests;
  float t;
  if (tester.hit(faces, f, t)) {
    ++counters.intercepted_faces;
    out.insert({t, f});
  }
}

// The faces list[0, n), in that order of hits' insertion (the hit list's order does not depend on
// it): Badouel's test four faces at a time where SSE2 is there, one by one otherwise.
template <IntersectTest Test>
inline void test_faces(const PreparedFaces& faces, const std::uint32_t* list, int n, const RayTester<Test>& tester,
                       HitList& out, GeometryCounters& counters) {
  int i = 0;
#if defined(__SSE2__)
  if constexpr (Test == IntersectTest::badouel) {
    for (; i + 4 <= n; i += 4) {
      const BadouelFace* f[4] = {&faces.faces[list[i]], &faces.faces[list[i + 1]], &faces.faces[list[i + 2]],
                                 &faces.faces[list[i + 3]]};
      float t[4];
      const int hits = intersect_badouel4(f, tester.ray, t);
      counters.ray_face_tests += 4;
      if (!hits) continue;
      for (int k = 0; k < 4; ++k)
        if (hits >> k & 1) {
          ++counters.intercepted_faces;
          out.insert({t[k], list[i + k]});
        }
    }
  }
#endif
  for (; i < n; ++i) test_face<Test>(faces, list[i], tester, out, counters);
}

}  // namespace rvx
