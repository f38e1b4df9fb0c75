#pragma once
// The surface half's two choices, made once per frame: the method (brute, rects, grid) and the
// ray-triangle test (Badouel, watertight) become template parameters of the per-ray code, so no
// ray or face pays a virtual call. The caster and the benches' surface pass both dispatch here.
#include <cstdint>
#include <type_traits>

#include "render/surface/bounding_rects.h"
#include "render/surface/brute.h"
#include "render/surface/methods.h"
#include "render/surface/viewport_grid.h"
#include "scene/camera.h"

namespace rvx {

// The three methods' objects for one view; rects and grid are the caller's (kept between
// frames with their buffers, see FrameCache).
struct SurfaceMethodSet {
  BruteForce brute;
  BoundingRects& rects;
  ViewportGrid& grid;

  // Readies `method` for a frame of `view`; returns the viewport cell count (grid), else 0.
  std::uint64_t prepare(SurfaceMethod method, const PreparedFaces& faces, const View& view, int cells);

  // f(method object), the object of `method` as its concrete type.
  template <class F>
  decltype(auto) visit(SurfaceMethod method, F&& f) const {
    switch (method) {
      case SurfaceMethod::brute: return f(brute);
      case SurfaceMethod::rects: return f(static_cast<const BoundingRects&>(rects));
      case SurfaceMethod::grid: break;
    }
    return f(static_cast<const ViewportGrid&>(grid));
  }
};

// f(std::integral_constant<IntersectTest, test>): the test as a compile-time value.
template <class F>
decltype(auto) with_intersect_test(IntersectTest test, F&& f) {
  if (test == IntersectTest::watertight) return f(std::integral_constant<IntersectTest, IntersectTest::watertight>{});
  return f(std::integral_constant<IntersectTest, IntersectTest::badouel>{});
}

}  // namespace rvx
