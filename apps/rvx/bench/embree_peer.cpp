// The Embree peer as a loadable module (see embree_peer.h): Embree 3 finding ALL hits of a ray.
// An intersect filter records each hit into the same sorted hit list our methods fill, then
// rejects it so traversal goes on.
#include "bench/embree_peer.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <limits>
#include <utility>
#include <vector>

#include "render/surface/hits.h"
#include "render/timing.h"

namespace {

using rvx::Clock;
using rvx::HitList;
using rvx::ms_since;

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

extern "C" __attribute__((visibility("default"))) RvxEmbreeResult rvx_embree_all_hits(
    const RvxEmbreeMesh* meshes, std::size_t mesh_count, const rvx::FloatRay* rays, std::size_t ray_count,
    int threads) {
  RvxEmbreeResult res{0.0, 0.0, 0};
  tbb::task_arena arena(threads > 0 ? threads : tbb::this_task_arena::max_concurrency());
  arena.execute([&] {
    RTCDevice device = rtcNewDevice(nullptr);
    RTCScene scene = rtcNewScene(device);
    std::vector<std::uint32_t> first_face;
    std::uint32_t faces = 0;
    for (std::size_t m = 0; m < mesh_count; ++m) {
      const RvxEmbreeMesh& mesh = meshes[m];
      first_face.push_back(faces);
      RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), mesh.vertex_count));
      for (std::size_t i = 0; i < 3 * mesh.vertex_count; ++i) v[i] = mesh.vertices[i];
      auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.triangle_count));
      for (std::size_t i = 0; i < 3 * mesh.triangle_count; ++i) idx[i] = mesh.indices[i];
      rtcSetGeometryIntersectFilterFunction(g, record_and_reject);
      rtcCommitGeometry(g);
      rtcAttachGeometry(scene, g);
      rtcReleaseGeometry(g);
      faces += std::uint32_t(mesh.triangle_count);
    }
    auto t0 = Clock::now();
    rtcCommitScene(scene);
    res.build_ms = ms_since(t0);

    tbb::enumerable_thread_specific<std::pair<HitList, std::uint64_t>> states;
    t0 = Clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ray_count, 256),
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
