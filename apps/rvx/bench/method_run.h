#pragma once
// One surface method timed on one scene and view, the unit of the paper bench's measurements:
// whole hybrid frames through render() and the surface pass alone on the same rays (the paper's
// "geometry only"), medians of repetitions, with the counts the paper tabulates.
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "render/caster.h"
#include "render/frame_cache.h"
#include "render/surface/prepared_faces.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace rvx {

// The middle value (the mean of the two middle ones for an even count); 0 for none.
double median(std::vector<double> values);

// A scene's faces prepared once (world positions, planes: view-independent), as an application
// rendering many frames of one scene prepares them, and how long that took.
struct SceneFaces {
  PreparedFaces faces;
  double prepare_ms = 0.0;
  SceneFaces() = default;
  explicit SceneFaces(const Scene& scene);
};

struct MethodRun {
  std::string method;
  bool sampled = false;      // geometry timed on every stride-th ray and scaled
  int stride = 1;
  int pass_stride = 1;       // geometry-only pass on every pass_stride-th ray, scaled
  double total_ms = 0.0;     // hybrid frame (median); estimated when sampled
  double frame_preprocess_ms = 0.0;
  double caster_geometry_cpu_ms = 0.0;  // the caster's in-loop geometry time, summed over threads
  double faces_prepare_ms = 0.0;  // prepare_faces, once per scene (not part of a frame)
  double geometry_ms = 0.0;  // surface pass: preprocess + trace (median), trace scaled if sampled
  double preprocess_ms = 0.0;
  double trace_ms = 0.0;
  std::uint64_t rays = 0, pixel_rect_tests = 0, ray_face_tests = 0, intercepted = 0, cells = 0;
  std::uint64_t samples = 0;
  int repetitions = 1;
};

struct MethodRunOptions {
  SurfaceMethod method = SurfaceMethod::grid;
  int cells = 0;  // viewport cells of the grid; 0: the default heuristic
  // Brute force and rects above this many pixel/face tests a frame are not rendered: their
  // geometry is timed on every n-th ray and scaled, and the total is the grid reference's
  // volume part plus the scaled geometry (labelled `sampled`). The grid is never sampled.
  double sample_above_tests = std::numeric_limits<double>::infinity();
  // The run whose counts and volume part a sampled run takes: intercepted faces and rects' face
  // tests equal the grid's (asserted by the tests).
  const MethodRun* grid_reference = nullptr;
  // Above this many tests only the geometry-only pass is sampled; the frames stay whole (--quick).
  double sample_pass_above_tests = std::numeric_limits<double>::infinity();
  int repetitions = 0;  // 0: the runner's count for the run's cost
  // The scene's faces prepared once by a caller that runs it many times; null: prepared here.
  const SceneFaces* faces = nullptr;
};

// Runs methods with one set of render settings, keeping per volume what an application keeps
// across frames: the empty-space bricks (rebuilt only when the volume or the tables'
// transparency changes) and the surface methods' buffers.
class MethodRunner {
 public:
  // `fast_repetitions` for the grid and cheap frames, `slow_repetitions` for frames of more than
  // 2e8 pixel/face tests (brute force at the larger sizes: seconds a frame).
  MethodRunner(const RenderSettings& settings, int fast_repetitions, int slow_repetitions);

  MethodRun run(const Scene& scene, const Camera& camera, const MethodRunOptions& options);

  const RenderSettings& settings() const { return settings_; }
  int fast_repetitions() const { return fast_repetitions_; }
  int slow_repetitions() const { return slow_repetitions_; }

 private:
  RenderSettings settings_;
  int fast_repetitions_, slow_repetitions_;
  std::map<const void*, FrameCache> caches_;  // by the volume's voxels
};

// Per-field medians of single-repetition runs; counts are the same in every repetition.
MethodRun median_run(const std::vector<MethodRun>& runs);

}  // namespace rvx
