#include "bench/embree_all_hits.h"

#include <dlfcn.h>

#include <filesystem>
#include <system_error>

#include "bench/embree_peer.h"

namespace rvx {
namespace {

// The module beside the running executable (build/bin); nullptr where it was not built.
RvxEmbreeAllHits peer() {
  static const RvxEmbreeAllHits fn = []() -> RvxEmbreeAllHits {
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return nullptr;
    const std::string path = (exe.parent_path() / kEmbreePeerModule).string();
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) return nullptr;
    return reinterpret_cast<RvxEmbreeAllHits>(dlsym(module, kEmbreePeerSymbol));
  }();
  return fn;
}

}  // namespace

bool embree_available() { return peer() != nullptr; }

EmbreeAllHitsResult embree_all_hits(const std::vector<TriangleMesh>& meshes,
                                    const std::vector<FloatRay>& rays, int threads) {
  EmbreeAllHitsResult res;
  const RvxEmbreeAllHits fn = peer();
  if (!fn) return res;
  // World vertices in float and the indices, as Embree's buffers take them; outside the timings
  // (the peer times the BVH build and the tracing only).
  std::vector<std::vector<float>> vertices(meshes.size());
  std::vector<RvxEmbreeMesh> views;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    for (const auto& v : meshes[m].world_vertices())
      for (int a = 0; a < 3; ++a) vertices[m].push_back(float(v[a]));
    static_assert(sizeof(glm::uvec3) == 3 * sizeof(std::uint32_t));
    views.push_back({vertices[m].data(), vertices[m].size() / 3,
                     reinterpret_cast<const std::uint32_t*>(meshes[m].triangles.data()), meshes[m].triangles.size()});
  }
  const RvxEmbreeResult r = fn(views.data(), views.size(), rays.data(), rays.size(), threads);
  res.build_ms = r.build_ms;
  res.trace_ms = r.trace_ms;
  res.hits = r.hits;
  return res;
}

}  // namespace rvx
