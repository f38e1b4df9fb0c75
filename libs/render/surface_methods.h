#pragma once
// The surface half of the hybrid caster: for one pixel's ray, every mesh intersection sorted by t.
// Three methods share this contract and give identical hits (hence identical images):
//   brute           tests every face;
//   bounding_rects  tests a face only if the pixel lies in the face's projected 2D rectangle;
//   viewport_grid   tests only the rectangles listed in the pixel's viewport cell.
// Each is a concrete type with prepare(...) and collect(...); the caster is instantiated per
// method, so the per-ray path has no virtual call.
#include <cstdint>
#include <string>

#include "render/intersect.h"

namespace rvx {

enum class SurfaceMethod { brute, rects, grid };
const char* to_string(SurfaceMethod method);

struct SurfaceHit {
  float t;
  std::uint32_t face;
};

// Order-independent: by t, ties by face index, so every method gives the same list.
inline bool hit_before(const SurfaceHit& a, const SurfaceHit& b) {
  return a.t < b.t || (a.t == b.t && a.face < b.face);
}

// Fixed capacity, sorted by insertion; a ray meeting more faces keeps the nearest ones.
struct HitList {
  static constexpr int capacity = 128;
  SurfaceHit hits[capacity];
  int count = 0;
  std::uint64_t dropped = 0;

  void clear() { count = 0; }
  void insert(SurfaceHit h) {
    if (count == capacity) {
      ++dropped;
      if (!hit_before(h, hits[count - 1])) return;
      --count;
    }
    int i = count++;
    while (i > 0 && hit_before(h, hits[i - 1])) {
      hits[i] = hits[i - 1];
      --i;
    }
    hits[i] = h;
  }
};

// Per-thread counts, summed at the end of a frame.
struct GeometryCounters {
  std::uint64_t pixel_rect_tests = 0;
  std::uint64_t ray_face_tests = 0;
  std::uint64_t intercepted_faces = 0;
};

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

}  // namespace rvx
