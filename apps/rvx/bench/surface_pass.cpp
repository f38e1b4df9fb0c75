#include "bench/surface_pass.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <chrono>

#include "render/frame_cache_parts.h"
#include "render/surface/brute.h"
#include "render/tiles.h"

namespace rvx {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

constexpr int kRunRays = 32;  // neighbouring rays of a row handed to collect_row at once, as the caster does

struct PassState {
  HitList hits[kRunRays];
  GeometryCounters counters;
};

template <IntersectTest Test, class Method>
void trace(const Method& method, const FrameRays& fr, tbb::enumerable_thread_specific<PassState>& states) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, fr.rays.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      PassState& st = states.local();
                      for (std::size_t i = r.begin(); i != r.end();) {
                        // A run of neighbouring pixels of one row (a single ray when sampled).
                        std::size_t n = 1;
                        while (n < kRunRays && i + n != r.end() && fr.pixels[i + n].y == fr.pixels[i].y &&
                               fr.pixels[i + n].x == fr.pixels[i].x + int(n))
                          ++n;
                        for (std::size_t k = 0; k < n; ++k) st.hits[k].clear();
                        method.template collect_row<Test>(fr.pixels[i].x, fr.pixels[i].y, int(n), &fr.rays[i],
                                                          st.hits, st.counters);
                        i += n;
                      }
                    });
}

template <class Method>
void trace_with(IntersectTest test, const Method& method, const FrameRays& fr,
                tbb::enumerable_thread_specific<PassState>& states) {
  if (test == IntersectTest::watertight) trace<IntersectTest::watertight>(method, fr, states);
  else trace<IntersectTest::badouel>(method, fr, states);
}

}  // namespace

FrameRays frame_rays(const Scene& scene, const Camera& camera, int stride) {
  FrameRays fr;
  const BoundingSphere b = scene.bounds();
  fr.view = make_view(camera, b.center, b.radius_mm);
  fr.bounds = projected_scene_bounds(scene, fr.view);
  fr.stride = std::max(stride, 1);
  if (fr.bounds.empty()) return fr;
  fr.total_rays = std::uint64_t(fr.bounds.x1 - fr.bounds.x0 + 1) * std::uint64_t(fr.bounds.y1 - fr.bounds.y0 + 1);
  std::uint64_t n = 0;
  for (int y = fr.bounds.y0; y <= fr.bounds.y1; ++y)
    for (int x = fr.bounds.x0; x <= fr.bounds.x1; ++x, ++n) {
      if (n % std::uint64_t(fr.stride) != 0) continue;
      const Ray ray = fr.view.pixel_ray(x, y);
      fr.pixels.push_back({x, y});
      fr.rays.push_back({glm::vec3(ray.origin), glm::vec3(ray.dir), float(ray.t_min)});
    }
  return fr;
}

SurfacePassResult surface_pass(const Scene& scene, const FrameRays& fr, SurfaceMethod method,
                               IntersectTest test, int cells, int threads,
                               const PreparedFaces* prepared, FrameCache* cache) {
  SurfacePassResult res;
  tbb::task_arena arena(threads > 0 ? threads : tbb::this_task_arena::max_concurrency());
  arena.execute([&] {
    auto t0 = Clock::now();
    PreparedFaces owned;
    if (!prepared) {
      owned = prepare_faces(scene.meshes);
      res.faces_ms = ms_since(t0);
    }
    const PreparedFaces& faces = prepared ? *prepared : owned;
    tbb::enumerable_thread_specific<PassState> states;
    BruteForce brute;
    FrameCache own;
    BoundingRects& rects = cache ? cache->parts().rects : own.parts().rects;
    ViewportGrid& grid = cache ? cache->parts().grid : own.parts().grid;
    t0 = Clock::now();
    switch (method) {
      case SurfaceMethod::brute: brute.prepare(faces); break;
      case SurfaceMethod::rects: rects.prepare(faces, fr.view); break;
      case SurfaceMethod::grid:
        grid.prepare(faces, fr.view, cells);
        res.cells = grid.cell_count();
        break;
    }
    res.preprocess_ms = ms_since(t0);
    t0 = Clock::now();
    switch (method) {
      case SurfaceMethod::brute: trace_with(test, brute, fr, states); break;
      case SurfaceMethod::rects: trace_with(test, rects, fr, states); break;
      case SurfaceMethod::grid: trace_with(test, grid, fr, states); break;
    }
    res.trace_ms = ms_since(t0);
    for (const PassState& st : states) {
      res.counters.pixel_rect_tests += st.counters.pixel_rect_tests;
      res.counters.ray_face_tests += st.counters.ray_face_tests;
      res.counters.intercepted_faces += st.counters.intercepted_faces;
      for (const HitList& h : st.hits) res.hits_dropped += h.dropped;
    }
  });
  res.rays = fr.rays.size();
  return res;
}

}  // namespace rvx
