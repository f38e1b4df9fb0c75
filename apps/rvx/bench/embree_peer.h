#pragma once
// The C interface of the Embree peer module (librvx_embree_peer.so, built from embree_peer.cpp
// where Embree 3 is installed, never installed itself): the benches load it at run time, so that
// the installed rvx does not depend on Embree. Plain arrays only: the module links no project
// library.
#include <cstddef>
#include <cstdint>

#include "render/surface/intersect.h"

extern "C" {

struct RvxEmbreeMesh {
  const float* vertices;    // world mm, x y z per vertex
  std::size_t vertex_count;
  const std::uint32_t* indices;  // three per triangle
  std::size_t triangle_count;
};

struct RvxEmbreeResult {
  double build_ms;
  double trace_ms;
  std::uint64_t hits;
};

// All hits of every ray against the meshes, on `threads` worker threads (0: all cores).
using RvxEmbreeAllHits = RvxEmbreeResult (*)(const RvxEmbreeMesh* meshes, std::size_t mesh_count,
                                             const rvx::FloatRay* rays, std::size_t ray_count, int threads);
}

namespace rvx {
inline constexpr const char* kEmbreePeerModule = "librvx_embree_peer.so";
inline constexpr const char* kEmbreePeerSymbol = "rvx_embree_all_hits";
}  // namespace rvx
