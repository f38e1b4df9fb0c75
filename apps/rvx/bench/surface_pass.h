#pragma once
// The surface half of a frame on its own: the same rays the caster casts (pixel centres inside
// the projected scene bounds), each collecting its sorted hits with one surface method, no volume.
// This is the seed paper's "geometry only" time; benchmarks also give these rays to other
// intersectors (Embree) so that every contender answers exactly the same queries.
#include <cstdint>
#include <vector>

#include "render/pixel_rect.h"
#include "render/surface/hits.h"
#include "render/surface/methods.h"
#include "render/surface/prepared_faces.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace rvx {

struct FrameCache;

struct FrameRays {
  View view;
  PixelRect bounds;                 // projected scene bounds: the pixels that get rays
  std::uint64_t total_rays = 0;     // pixels inside `bounds`
  int stride = 1;                   // every stride-th ray of the frame (row-major) is kept
  std::vector<glm::ivec2> pixels;   // the kept rays' pixels
  std::vector<FloatRay> rays;
};

// The frame's rays exactly as render() builds them; stride > 1 keeps a labelled sample.
FrameRays frame_rays(const Scene& scene, const Camera& camera, int stride = 1);

struct SurfacePassResult {
  double faces_ms = 0.0;       // prepare_faces (world positions, Badouel planes), when done here
  double preprocess_ms = 0.0;  // method.prepare: projection, rectangles, cell lists
  double trace_ms = 0.0;       // wall time of collecting every ray's hits
  GeometryCounters counters;
  std::uint64_t rays = 0;
  std::uint64_t cells = 0;
  std::uint64_t hits_dropped = 0;
  double geometry_ms() const { return faces_ms + preprocess_ms + trace_ms; }
};

// `threads` 0: all cores. Hits are collected into a per-thread list and dropped (as the caster
// does before compositing).
// `prepared`: the scene's prepare_faces() made once (faces_ms is then 0); nullptr: made here.
// `cache`: the methods' buffers kept across passes, as render() keeps them (FrameCache).
SurfacePassResult surface_pass(const Scene& scene, const FrameRays& rays, SurfaceMethod method,
                               IntersectTest test, int cells, int threads = 0,
                               const PreparedFaces* prepared = nullptr, FrameCache* cache = nullptr);

}  // namespace rvx
