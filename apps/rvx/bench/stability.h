#pragma once
// `rvx bench stability`: the cases that break ray casters, each rendered with every surface
// method and ray-triangle test, and counted in rays and pixels that go wrong:
//   - odd-parity rays: a ray meets each closed mesh an even number of times from outside (odd
//     from inside); the rays are the frame's own, collected by the method as the caster does;
//   - pixels off the case's reference by more than 2/255 in a channel (the reference is the
//     well-conditioned version of the case: the scene at the origin, the surface moved off the
//     voxel plane, the 1/16-voxel step, no early termination; brute force, watertight test);
//   - NaN/Inf pixels;
//   - pixels that differ (bitwise) from brute force with the same test, and between one thread
//     and all threads.
// Cases: grazing rays, coincident faces of two meshes, intersecting meshes, a surface on a voxel
// plane and a segment boundary, the camera inside the volume and inside a mesh, 1 um slivers
// beside 1 m faces, scenes around -700 mm and at extreme zoom, steps 4 .. 1/16 voxel, ERT
// thresholds near 1, non-finite voxels.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "render/surface/methods.h"
#include "scene/result.h"

namespace rvx {

struct StabilityRow {
  std::string case_name;  // e.g. "grazing"
  std::string variant;    // e.g. "axis-aligned, rays through edges"
  IntersectTest test = IntersectTest::watertight;
  SurfaceMethod method = SurfaceMethod::brute;
  std::uint64_t rays = 0;            // rays with a parity to check (0: no closed mesh in the case)
  std::uint64_t odd_rays = 0;        // rays whose hit count has the wrong parity for a closed mesh
  std::uint64_t hits_dropped = 0;    // hits beyond a ray's list capacity
  std::uint64_t pixels = 0;          // pixels compared with the reference
  std::uint64_t off_pixels = 0;      // off the reference by > 2/255 in some channel
  double max_off_255 = 0.0;          // largest channel difference, in 1/255
  std::uint64_t nonfinite_pixels = 0;
  std::uint64_t differ_from_brute = 0;    // pixels not bitwise brute force's (same test)
  std::uint64_t differ_across_threads = 0;  // pixels not bitwise the one-thread frame's
};

struct StabilityOptions {
  int threads = 0;     // 0: all cores (compared with one thread)
  bool quick = false;  // smaller images, fewer variants (for tests)
  std::string only_case;  // run only the case of this name ("far from origin"); empty: all
  std::function<void(const std::string&)> progress;  // one line per case variant
};

Result<std::vector<StabilityRow>> run_stability(const StabilityOptions& options);

// One line per case variant and test: the counts of the three methods side by side.
std::string stability_table(const std::vector<StabilityRow>& rows);
std::string stability_json(const std::vector<StabilityRow>& rows);

// The targets: 0 NaN/Inf pixels everywhere, 0 odd-parity rays with the watertight test,
// methods bitwise identical (to brute force, and across thread counts) everywhere. One line per
// target, "met" or "MISSED" with where.
std::vector<std::string> stability_verdict(const std::vector<StabilityRow>& rows);

}  // namespace rvx
