#include "bench/paper_measurements.h"

#include <algorithm>
#include <ostream>

#include "bench/embree_all_hits.h"
#include "bench/surface_pass.h"
#include "bench/table_text.h"

namespace rvx {
namespace {

// The position of the paper's largest mesh among the bench's face counts.
std::size_t paper_head_index(const PaperBenchData& d) {
  return std::size_t(std::find(d.face_counts.begin(), d.face_counts.end(), kPaperHeadFaces) - d.face_counts.begin());
}

Scene scene_of(const PaperBenchSetup& setup, std::size_t head_index) {
  return paper_bench_scene(setup.data.brain, setup.data.heads[head_index]);
}

// Embree on a frame's rays, repetitions by the runner's fast count; none without Embree.
std::optional<EmbreeRun> embree_run(const Scene& scene, const Camera& camera, int repetitions, int threads) {
  if (!embree_available()) return std::nullopt;
  const FrameRays fr = frame_rays(scene, camera, 1);
  std::vector<double> build, trace;
  EmbreeAllHitsResult last;
  for (int i = 0; i < repetitions; ++i) {
    last = embree_all_hits(scene.meshes, fr.rays, threads);
    build.push_back(last.build_ms);
    trace.push_back(last.trace_ms);
  }
  return EmbreeRun{median(build), median(trace), last.hits, fr.rays.size()};
}

}  // namespace

MethodRunner make_paper_runner(const PaperBenchSetup& setup) {
  RenderSettings settings;
  settings.threads = setup.threads;
  settings.intersect = IntersectTest::badouel;  // as the paper
  return MethodRunner(settings, setup.quick ? 5 : 9, setup.quick ? 1 : 2);
}

PaperTableRuns measure_paper_tables(MethodRunner& runner, const PaperBenchSetup& setup) {
  std::vector<Scene> scenes;
  std::vector<SceneFaces> faces_of;
  std::vector<double> frame_rays_n;
  for (std::size_t i = 0; i < kPaperFaceCounts.size(); ++i) {
    scenes.push_back(scene_of(setup, i));
    faces_of.emplace_back(scenes.back());
    frame_rays_n.push_back(double(frame_rays(scenes.back(), setup.camera, 1 << 30).total_rays));
  }
  MethodRunOptions grid;
  grid.method = SurfaceMethod::grid;
  grid.cells = kPaperCells;
  grid.repetitions = 1;
  MethodRunOptions other = grid;
  other.sample_above_tests = 1.2e9;  // paper sizes: brute force is timed whole (1e9 tests at 9,184)
  if (setup.quick) other.sample_pass_above_tests = 3e8;
  std::map<std::size_t, std::map<std::string, std::vector<MethodRun>>> reps;
  const int fast = runner.fast_repetitions();
  for (int rep = 0; rep < fast; ++rep) {
    setup.log << "360x360, paper sizes, repetition " << rep + 1 << " of " << fast << " ...\n" << std::flush;
    // Grid frames (tens of ms) three times per repetition, round robin over the sizes: their
    // differences (Table 2's growth) are a few ms, so they get the most samples.
    for (int g = 0; g < 3; ++g)
      for (std::size_t i = 0; i < kPaperFaceCounts.size(); ++i) {
        grid.faces = &faces_of[i];
        reps[kPaperFaceCounts[i]]["grid"].push_back(runner.run(scenes[i], setup.camera, grid));
      }
    for (std::size_t i = 0; i < kPaperFaceCounts.size(); ++i) {
      auto& r = reps[kPaperFaceCounts[i]];
      const MethodRun grid_run = r["grid"].back();
      const bool slow = frame_rays_n[i] * double(kPaperFaceCounts[i]) >= 2e8;
      if (rep < runner.slow_repetitions() || !slow) {
        other.faces = &faces_of[i];
        other.grid_reference = &grid_run;
        other.method = SurfaceMethod::rects;
        r["rects"].push_back(runner.run(scenes[i], setup.camera, other));
        other.method = SurfaceMethod::brute;
        r["brute"].push_back(runner.run(scenes[i], setup.camera, other));
      }
    }
  }
  PaperTableRuns runs;
  for (auto& [f, ms] : reps)
    for (auto& [m, v] : ms) runs[f][m] = median_run(v);
  return runs;
}

std::vector<EmbreeBesideGrid> measure_embree_beside_grid(const MethodRunner& runner, const PaperBenchSetup& setup) {
  std::vector<EmbreeBesideGrid> rows;
  const int reps = runner.fast_repetitions();
  const IntersectTest test = runner.settings().intersect;
  for (std::size_t i = 0; i < kPaperFaceCounts.size(); ++i) {
    const Scene scene = scene_of(setup, i);
    // Embree, the grid with the paper's cells and with the heuristic's, on the same rays,
    // repetitions interleaved.
    const FrameRays fr = frame_rays(scene, setup.camera, 1);
    const PreparedFaces prepared = prepare_faces(scene.meshes);
    FrameCache cache;
    std::vector<double> e_build, e_trace, g_geo, g_trace, h_geo;
    EmbreeAllHitsResult elast;
    SurfacePassResult glast, hlast;
    for (int k = 0; k < reps; ++k) {
      if (embree_available()) {
        elast = embree_all_hits(scene.meshes, fr.rays, setup.threads);
        e_build.push_back(elast.build_ms);
        e_trace.push_back(elast.trace_ms);
      }
      glast = surface_pass(scene, fr, SurfaceMethod::grid, test, kPaperCells, setup.threads, &prepared, &cache);
      g_geo.push_back(glast.preprocess_ms + glast.trace_ms);
      g_trace.push_back(glast.trace_ms);
      hlast = surface_pass(scene, fr, SurfaceMethod::grid, test, 0, setup.threads, &prepared, &cache);
      h_geo.push_back(hlast.preprocess_ms + hlast.trace_ms);
    }
    EmbreeBesideGrid row;
    row.faces = kPaperFaceCounts[i];
    MethodRun& h = row.heuristic;
    h.method = "grid";
    h.geometry_ms = median(h_geo);
    h.cells = hlast.cells;
    h.intercepted = hlast.counters.intercepted_faces;
    h.pixel_rect_tests = hlast.counters.pixel_rect_tests;
    h.ray_face_tests = hlast.counters.ray_face_tests;
    h.rays = hlast.rays;
    h.repetitions = reps;
    row.grid_geometry_ms = median(g_geo);
    row.grid_trace_ms = median(g_trace);
    row.grid_intercepted = glast.counters.intercepted_faces;
    if (embree_available()) row.embree = EmbreeRun{median(e_build), median(e_trace), elast.hits, fr.rays.size()};
    rows.push_back(row);
  }
  return rows;
}

std::vector<BeyondPaperCase> measure_beyond_paper(MethodRunner& runner, const PaperBenchSetup& setup,
                                                  const PaperTableRuns& tables) {
  const PaperBenchData& d = setup.data;
  struct Case {
    std::size_t faces_index;
    int px;
  };
  std::vector<Case> cases;
  for (std::size_t i = 0; i < d.face_counts.size(); ++i) cases.push_back({i, kPaperViewportPx});
  for (int px : {720, 1440}) {
    cases.push_back({paper_head_index(d), px});
    cases.push_back({d.face_counts.size() - 1, px});
  }
  std::vector<BeyondPaperCase> out;
  for (const Case& c : cases) {
    BeyondPaperCase row;
    row.faces = d.face_counts[c.faces_index];
    row.viewport_px = c.px;
    const Scene scene = scene_of(setup, c.faces_index);
    Camera cc = setup.camera;
    cc.width = cc.height = c.px;
    setup.log << c.px << "x" << c.px << ", " << row.faces << " faces ...\n" << std::flush;
    // Keep the paper's cell size (360/32 px) on larger viewports: 1,024 cells per 360x360.
    const int scale = c.px / kPaperViewportPx;
    const int cells = kPaperCells * scale * scale;
    const int reps = c.px == 360 ? 3 : (c.px == 720 ? 2 : 1);
    const auto measured = tables.find(row.faces);
    const bool in_tables = c.px == kPaperViewportPx && measured != tables.end();
    MethodRunOptions grid;
    grid.method = SurfaceMethod::grid;
    grid.cells = cells;
    grid.repetitions = reps;
    row.grid = in_tables ? measured->second.at("grid") : runner.run(scene, cc, grid);
    MethodRunOptions heuristic = grid;
    heuristic.cells = 0;
    row.heuristic = runner.run(scene, cc, heuristic);
    MethodRunOptions sampled;
    sampled.cells = cells;
    sampled.grid_reference = &row.grid;
    sampled.sample_above_tests = 5e7;
    sampled.repetitions = 1;
    sampled.method = SurfaceMethod::rects;
    row.rects = in_tables ? measured->second.at("rects") : runner.run(scene, cc, sampled);
    sampled.method = SurfaceMethod::brute;
    row.brute = in_tables ? measured->second.at("brute") : runner.run(scene, cc, sampled);
    row.embree = embree_run(scene, cc, runner.fast_repetitions(), setup.threads);
    out.push_back(row);
  }
  return out;
}

std::vector<GrowthRow> measure_growth(MethodRunner& runner, const PaperBenchSetup& setup) {
  const PaperBenchData& d = setup.data;
  const int reps = 2 * runner.fast_repetitions();
  const Scene small = scene_of(setup, paper_head_index(d)), large = scene_of(setup, d.face_counts.size() - 1);
  const SceneFaces small_faces(small), large_faces(large);  // once, not per repetition
  const int cell_choices[] = {0, kPaperCells};
  std::map<int, std::vector<MethodRun>> at_small, at_large;
  MethodRunOptions o;
  o.method = SurfaceMethod::grid;
  o.repetitions = 1;
  // Repetitions interleave the two sizes and both cell choices.
  for (int rep = 0; rep < reps; ++rep) {
    setup.log << "growth 9,184 -> 1M, repetition " << rep + 1 << " of " << reps << " ...\n" << std::flush;
    for (int cells : cell_choices) {
      o.cells = cells;
      o.faces = &small_faces;
      at_small[cells].push_back(runner.run(small, setup.camera, o));
      o.faces = &large_faces;
      at_large[cells].push_back(runner.run(large, setup.camera, o));
    }
  }
  std::vector<GrowthRow> rows;
  for (int cells : cell_choices) rows.push_back({cells, median_run(at_small[cells]), median_run(at_large[cells])});
  return rows;
}

OddRays measure_odd_rays(const PaperBenchSetup& setup) {
  const TriangleMesh& head = setup.data.heads[paper_head_index(setup.data)];
  const TriangleMesh cube = make_grid_cube(32);
  const TriangleMesh sphere = make_sphere({0.3, -0.2, 0.1}, 50.0, 40, 64);
  struct Case {
    std::string mesh, rays;
    const TriangleMesh* m;
    std::vector<FloatRay> r;
  };
  const int random_n = setup.quick ? 5000 : 20000;
  const std::string head_label = "head " + thousands(double(head.triangles.size())) + " f";
  const std::vector<Case> cases = {
      {"grid cube 32 (12,288 f)", "(a) random", &cube, random_rays_through(cube, random_n, 1)},
      {"grid cube 32 (12,288 f)", "(b) axis rays on vertices", &cube, axis_rays_through_grid_cube(32)},
      {"grid cube 32 (12,288 f)", "(b) at vertices/edges", &cube, rays_at_shared_features(cube, 2)},
      {"sphere (4,992 f)", "(a) random", &sphere, random_rays_through(sphere, random_n, 3)},
      {"sphere (4,992 f)", "(b) at vertices/edges", &sphere, rays_at_shared_features(sphere, 4)},
      {head_label, "(a) random", &head, random_rays_through(head, random_n, 5)},
      {head_label, "(b) at vertices/edges", &head, rays_at_shared_features(head, 6)},
  };
  OddRays out;
  for (const auto& c : cases) {
    const PreparedFaces faces = prepare_faces({*c.m});
    out.cases.push_back({c.mesh, c.rays, c.r.size(), open_edge_count(*c.m),
                         count_odd_rays(faces, c.r, IntersectTest::badouel),
                         count_odd_rays(faces, c.r, IntersectTest::watertight)});
  }
  out.head_boundary_edges = open_edge_count(head);
  return out;
}

}  // namespace rvx
