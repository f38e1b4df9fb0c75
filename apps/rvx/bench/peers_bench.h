#pragma once
// `rvx bench peers`: how a user meets the caster, and against what. The one-time work of a
// first frame (empty-space bricks, occupancy, prepared faces against Embree's BVH build), the
// first frame of `rvx render` against its warm frames (the real executable, cold), our caster
// beside VTK 9's vtkFixedPointVolumeRayCastMapper on the same volumes, tables, steps, views,
// viewports and threads (speed and error against our 1/16-voxel reference, side by side), the
// clinical CT targets, and how the warm frame's cost grows with rays, voxels and samples.
#include <iosfwd>
#include <string>
#include <vector>

#include "scene/result.h"

namespace rvx {

struct PeersBenchOptions {
  bool quick = false;  // fewer repetitions and cases (a few minutes)
  std::string data_dir = "/usr/share/mricron/templates";
  int threads = 0;     // 0: all cores, for both renderers
  // Sections to run (empty: all): "one-time", "first-frames", "vtk" (with the CT targets), "growth".
  std::vector<std::string> only;
  bool runs(const std::string& section) const;
};

// Prints the tables to `out` (progress to `log`) and returns the results as JSON text.
Result<std::string> run_peers_bench(const PeersBenchOptions& options, std::ostream& out, std::ostream& log);

}  // namespace rvx
