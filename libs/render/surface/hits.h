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
  GeometryCounters& operator+=(const GeometryCounters& o) {
    pixel_rect_tests += o.pixel_rect_tests;
    ray_face_tests += o.ray_face_tests;
    intercepted_faces += o.intercepted_faces;
    return *this;
  }
};

// Rays of one tile row handed to a surface method at once (ViewportGrid::collect_row gathers
// all their candidate faces before testing any).
inline constexpr int kRowRays = 32;

// One thread's hit lists for such a run of rays, and its counts over the frame.
struct RowHits {
  HitList hits[kRowRays];
  GeometryCounters counters;
  std::uint64_t dropped() const {
    std::uint64_t n = 0;
    for (const HitList& h : hits) n += h.dropped;
    return n;
  }
};

}  // namespace rvx
