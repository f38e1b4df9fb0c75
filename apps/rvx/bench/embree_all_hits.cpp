#include "bench/embree_all_hits.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <limits>

#include "render/surface/ray_tester.h"
#include "render/timing.h"

#ifdef RVX_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace rvx {

#ifdef RVX_HAVE_EMBREE
namespace {

// Embree hands the context back to the filter: ours carries the ray's hit list.
struct AllHitsContext {
  RTCIntersectContext embree;
  HitList* hits;
  const std::uint32_t* first_face;
  std::uint64_t count;
};

void record_and_reject(const RTCFilterFunctionNArguments* args) {
  auto* ctx = reinterpret_cast<AllHitsContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const float t = RTCRayN_tfar(args->ray, args->N, i);
    const unsigned geom = RTCHitN_geomID(args->hit, args->N, i);
    const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
    ctx->hits->insert({t, ctx->first_face[geom] + prim});
    ++ctx->count;
    args->valid[i] = 0;  // reject: traversal continues to the next hit
  }
}

}  // namespace

bool embree_available() { return true; }

EmbreeAllHitsResult embree_all_hits(const std::vector<TriangleMesh>& meshes,
                                    const std::vector<FloatRay>& rays, int threads) {
  EmbreeAllHitsResult res;
  tbb::task_arena arena(threads > 0 ? threads : tbb::this_task_arena::max_concurrency());
  arena.execute([&] {
    RTCDevice device = rtcNewDevice(nullptr);
    RTCScene scene = rtcNewScene(device);
    std::vector<std::uint32_t> first_face;
    std::uint32_t faces = 0;
    for (const auto& m : meshes) {
      first_face.push_back(faces);
      RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
      const auto world = m.world_vertices();
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), world.size()));
      for (std::size_t i = 0; i < world.size(); ++i)
        for (int a = 0; a < 3; ++a) v[3 * i + a] = float(world[i][a]);
      auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), m.triangles.size()));
      for (std::size_t i = 0; i < m.triangles.size(); ++i)
        for (int a = 0; a < 3; ++a) idx[3 * i + a] = m.triangles[i][a];
      rtcSetGeometryIntersectFilterFunction(g, record_and_reject);
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene, g);
      rtcReleaseGeometry(g);
      faces += std::uint32_t(m.triangles.size());
    }
    auto t0 = Clock::now();
    rtcCommitScene(scene);
    res.build_ms = ms_since(t0);

    tbb::enumerable_thread_specific<std::pair<HitList, std::uint64_t>> states;
    t0 = Clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 256),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        auto& st = states.local();
                        AllHitsContext ctx;
                        rtcInitIntersectContext(&ctx.embree);
                        ctx.hits = &st.first;
                        ctx.first_face = first_face.data();
                        ctx.count = 0;
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          st.first.clear();
                          RTCRayHit rh;
                          rh.ray.org_x = rays[i].origin.x;
                          rh.ray.org_y = rays[i].origin.y;
                          rh.ray.org_z = rays[i].origin.z;
                          rh.ray.dir_x = rays[i].dir.x;
                          rh.ray.dir_y = rays[i].dir.y;
                          rh.ray.dir_z = rays[i].dir.z;
                          rh.ray.tnear = rays[i].t_min;
                          rh.ray.tfar = std::numeric_limits<float>::infinity();
                          rh.ray.mask = ~0u;
                          rh.ray.flags = 0;
                          rh.ray.time = 0.f;
                          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                          rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                          rtcIntersect1(scene, &ctx.embree, &rh);
                        }
                        st.second += ctx.count;
                      });
    res.trace_ms = ms_since(t0);
    for (const auto& st : states) res.hits += st.second;
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  });
  return res;
}

#else

bool embree_available() { return false; }
EmbreeAllHitsResult embree_all_hits(const std::vector<TriangleMesh>&, const std::vector<FloatRay>&, int) {
  return {};
}

#endif

}  // namespace rvx
