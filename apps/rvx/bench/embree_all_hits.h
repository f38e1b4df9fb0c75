#pragma once
// The peer a user would pick for the surface half: Embree 3 finding ALL hits of a ray (an
// intersect filter records each hit into the same sorted hit list our methods fill, then rejects
// it so traversal goes on). Loaded at run time from the peer module beside the executable
// (embree_peer.h), built only where Embree 3 is installed and never installed: without it
// embree_available() is false.
#include <cstdint>
#include <vector>

#include "render/surface/intersect.h"
#include "scene/mesh.h"

namespace rvx {

struct EmbreeAllHitsResult {
  double build_ms = 0.0;   // BVH build (rtcCommitScene), separate from tracing
  double trace_ms = 0.0;   // wall time over all rays
  std::uint64_t hits = 0;  // intersections found over all rays
};

bool embree_available();

// Builds a BVH over `meshes` (world coordinates) and traces every ray for all its hits on
// `threads` worker threads (0: all cores).
EmbreeAllHitsResult embree_all_hits(const std::vector<TriangleMesh>& meshes,
                                    const std::vector<FloatRay>& rays, int threads = 0);

}  // namespace rvx
