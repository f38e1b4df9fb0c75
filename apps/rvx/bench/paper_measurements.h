#pragma once
// The paper bench's experiments on the paper scene (bench/paper_scene), each returning what it
// measured; bench/paper_report prints and serialises the results.
//   Tables 1-2: brute, rects and grid at the paper's face counts, 360x360, the paper's cells.
//   Embree beside the grid: Embree 3 all-hits and the grid (the paper's cells and the heuristic)
//     on the same rays.
//   Beyond the paper: larger meshes and viewports, brute and rects on a ray sample there.
//   Growth: 9,184 -> 1M faces from grid frames measured side by side.
//   Odd rays: rays through closed meshes meeting them an odd number of times, per test.
// Repetitions interleave what is compared (face counts, methods, peers), so that a change in the
// machine's load during the bench favours none of them.
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench/closed_mesh_rays.h"
#include "bench/method_run.h"
#include "bench/paper_scene.h"

namespace rvx {

inline constexpr int kPaperCells = 1024;     // the paper's viewport grid at 360x360
inline constexpr int kPaperViewportPx = 360;

// What every experiment shares.
struct PaperBenchSetup {
  const PaperBenchData& data;
  Camera camera;     // 360x360, zoomed to the paper's ray count (paper_bench_camera)
  bool quick = false;
  int threads = 0;   // 0: all cores
  std::ostream& log; // progress lines
};

// The paper bench's runner: Badouel's test (as the paper), the setup's threads, repetitions for
// a shared, noisy machine (the grid frames, tens of ms, get many; brute force at the larger
// sizes, seconds a frame, few).
MethodRunner make_paper_runner(const PaperBenchSetup& setup);

// Per face count, per method name ("brute", "rects", "grid"): the medians.
using PaperTableRuns = std::map<std::size_t, std::map<std::string, MethodRun>>;
PaperTableRuns measure_paper_tables(MethodRunner& runner, const PaperBenchSetup& setup);

// Embree 3's all-hits peer on one frame's rays (medians; the hits of the last run).
struct EmbreeRun {
  double build_ms = 0.0, trace_ms = 0.0;
  std::uint64_t hits = 0, rays = 0;
};

struct EmbreeBesideGrid {
  std::size_t faces = 0;
  std::optional<EmbreeRun> embree;  // none: Embree not built in
  double grid_geometry_ms = 0.0;    // the paper's cells: preprocess + trace
  double grid_trace_ms = 0.0;
  std::uint64_t grid_intercepted = 0;
  MethodRun heuristic;              // the default cells, geometry pass only
};
std::vector<EmbreeBesideGrid> measure_embree_beside_grid(const MethodRunner& runner, const PaperBenchSetup& setup);

struct BeyondPaperCase {
  std::size_t faces = 0;
  int viewport_px = 0;
  MethodRun grid, heuristic, rects, brute;  // grid: cells of the paper's size in pixels
  std::optional<EmbreeRun> embree;
};
// Every face count at 360x360, then 9,184 faces and the largest at 720x720 and 1440x1440;
// 360x360 runs at the paper's sizes are taken from `tables`.
std::vector<BeyondPaperCase> measure_beyond_paper(MethodRunner& runner, const PaperBenchSetup& setup,
                                                  const PaperTableRuns& tables);

struct GrowthRow {
  int cells = 0;  // 0: the default heuristic
  MethodRun small, large;  // 9,184 and the largest face count, medians
  double growth_percent() const { return 100.0 * (large.total_ms / small.total_ms - 1.0); }
};
// The default cells, then the paper's.
std::vector<GrowthRow> measure_growth(MethodRunner& runner, const PaperBenchSetup& setup);

struct OddRaysCase {
  std::string mesh, rays;  // labels
  std::size_t ray_count = 0;
  std::size_t boundary_edges = 0;  // of the mesh: 0 for a closed one
  OddRayCount badouel, watertight;
};
struct OddRays {
  std::vector<OddRaysCase> cases;
  std::size_t head_boundary_edges = 0;
};
OddRays measure_odd_rays(const PaperBenchSetup& setup);

}  // namespace rvx
