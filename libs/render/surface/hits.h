#pragma once
// One ray's surface hits, sorted by t, in a fixed-capacity list (no allocation per ray), and the
// counts the seed paper's Table 1 reports.
#include <cstdint>

namespace rvx {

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

}  // namespace rvx
