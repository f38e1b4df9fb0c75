#include "bench/surface_pass.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "render/frame_cache_parts.h"
#include "render/surface/dispatch.h"
#include "render/tiles.h"
#include "render/timing.h"

namespace rvx {
namespace {

// Neighbouring rays of a row go to collect_row together, as the caster hands them.
template <IntersectTest Test, class Method>
void trace(const Method& method, const FrameRays& fr, tbb::enumerable_thread_specific<RowHits>& states) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, fr.rays.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      RowHits& st = states.local();
                      for (std::size_t i = r.begin(); i != r.end();) {
                        // A run of neighbouring pixels of one row (a single ray when sampled).
                        std::size_t n = 1;
                        while (n < kRowRays && i + n != r.end() && fr.pixels[i + n].y == fr.pixels[i].y &&
                               fr.pixels[i + n].x == fr.pixels[i].x + int(n))
                          ++n;
                        for (std::size_t k = 0; k < n; ++k) st.hits[k].clear();
                        method.template collect_row<Test>(fr.pixels[i].x, fr.pixels[i].y, int(n), &fr.rays[i],
                                                          st.hits, st.counters);
                        i += n;
                      }
                    });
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
    tbb::enumerable_thread_specific<RowHits> states;
    FrameCache own;
    FrameCache::Parts& parts = cache ? cache->parts() : own.parts();
    SurfaceMethodSet methods{{}, parts.rects, parts.grid};
    t0 = Clock::now();
    res.cells = methods.prepare(method, faces, fr.view, cells);
    res.preprocess_ms = ms_since(t0);
    t0 = Clock::now();
    methods.visit(method, [&](const auto& m) {
      with_intersect_test(test, [&](auto t) { trace<decltype(t)::value>(m, fr, states); });
    });
    res.trace_ms = ms_since(t0);
    for (const RowHits& st : states) {
      res.counters += st.counters;
      res.hits_dropped += st.dropped();
    }
  });
  res.rays = fr.rays.size();
  return res;
}

}  // namespace rvx
