#pragma once
// What every surface method does per candidate face: the ray-triangle test chosen at compile
// time (per-ray constants built once per ray), the counters, the insertion into the hit list.
#include <cstdint>

#include "render/surface/hits.h"
#include "render/surface/intersect.h"
#include "render/surface/methods.h"
#include "render/surface/prepared_faces.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rvx {

#if defined(__SSE2__)
// intersect_badouel (intersect.h) of one ray against four faces, one face a lane: the same float operations
// in the same order (glm::dot sums x, y, then z), so the same answers bit for bit. Bit i of the
// result: face f[i] is hit, at t_out[i].
inline int intersect_badouel4(const BadouelFace* const f[4], const FloatRay& ray, float t_out[4]) {
  __m128 nx = _mm_loadu_ps(&f[0]->normal.x), ny = _mm_loadu_ps(&f[1]->normal.x), nz = _mm_loadu_ps(&f[2]->normal.x),
         pd = _mm_loadu_ps(&f[3]->normal.x);
  _MM_TRANSPOSE4_PS(nx, ny, nz, pd);  // normal x, y, z and plane_d of the four faces
  __m128 a1 = _mm_loadu_ps(&f[0]->a1), a2 = _mm_loadu_ps(&f[1]->a1), u1 = _mm_loadu_ps(&f[2]->a1),
         v1 = _mm_loadu_ps(&f[3]->a1);
  _MM_TRANSPOSE4_PS(a1, a2, u1, v1);
  const __m128 u2 = _mm_setr_ps(f[0]->u2, f[1]->u2, f[2]->u2, f[3]->u2);
  const __m128 v2 = _mm_setr_ps(f[0]->v2, f[1]->v2, f[2]->v2, f[3]->v2);
  const __m128i i1 = _mm_setr_epi32(f[0]->i1, f[1]->i1, f[2]->i1, f[3]->i1);
  const __m128i i2 = _mm_setr_epi32(f[0]->i2, f[1]->i2, f[2]->i2, f[3]->i2);
  const __m128 dx = _mm_set1_ps(ray.dir.x), dy = _mm_set1_ps(ray.dir.y), dz = _mm_set1_ps(ray.dir.z);
  const __m128 ox = _mm_set1_ps(ray.origin.x), oy = _mm_set1_ps(ray.origin.y), oz = _mm_set1_ps(ray.origin.z);
  const __m128 zero = _mm_setzero_ps(), sign = _mm_set1_ps(-0.f);
  const __m128 denom = _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, dx), _mm_mul_ps(ny, dy)), _mm_mul_ps(nz, dz));
  const __m128 num =
      _mm_xor_ps(_mm_add_ps(pd, _mm_add_ps(_mm_add_ps(_mm_mul_ps(nx, ox), _mm_mul_ps(ny, oy)), _mm_mul_ps(nz, oz))), sign);
  const __m128 ad = _mm_andnot_ps(sign, denom);
  const __m128 pos = _mm_cmpgt_ps(denom, zero);
  const __m128 sn = _mm_or_ps(_mm_and_ps(pos, num), _mm_andnot_ps(pos, _mm_xor_ps(num, sign)));
  // origin[i] and dir[i] per lane (i1 is 0 or 1, i2 1 or 2: see prepare_badouel).
  auto pick = [](__m128i axis, __m128 x, __m128 y, __m128 z) {
    const __m128 is_x = _mm_castsi128_ps(_mm_cmpeq_epi32(axis, _mm_setzero_si128()));
    const __m128 is_y = _mm_castsi128_ps(_mm_cmpeq_epi32(axis, _mm_set1_epi32(1)));
    return _mm_or_ps(_mm_or_ps(_mm_and_ps(is_x, x), _mm_and_ps(is_y, y)), _mm_andnot_ps(_mm_or_ps(is_x, is_y), z));
  };
  const __m128 u0 = _mm_add_ps(_mm_mul_ps(_mm_sub_ps(pick(i1, ox, oy, oz), a1), ad), _mm_mul_ps(sn, pick(i1, dx, dy, dz)));
  const __m128 v0 = _mm_add_ps(_mm_mul_ps(_mm_sub_ps(pick(i2, ox, oy, oz), a2), ad), _mm_mul_ps(sn, pick(i2, dx, dy, dz)));
  const __m128 beta = _mm_sub_ps(_mm_mul_ps(v0, u1), _mm_mul_ps(u0, v1));
  const __m128 alpha = _mm_sub_ps(_mm_mul_ps(u0, v2), _mm_mul_ps(v0, u2));
  __m128 hit = _mm_and_ps(_mm_cmpneq_ps(denom, zero), _mm_cmpge_ps(sn, _mm_mul_ps(_mm_set1_ps(ray.t_min), ad)));
  hit = _mm_and_ps(hit, _mm_and_ps(_mm_cmpge_ps(beta, zero), _mm_cmple_ps(beta, ad)));
  hit = _mm_and_ps(hit, _mm_and_ps(_mm_cmpge_ps(alpha, zero), _mm_cmple_ps(_mm_add_ps(alpha, beta), ad)));
  const int bits = _mm_movemask_ps(hit);
  if (bits) _mm_storeu_ps(t_out, _mm_div_ps(num, denom));
  return bits;
}
#endif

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
