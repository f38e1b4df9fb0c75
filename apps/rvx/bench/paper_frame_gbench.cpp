// Google Benchmark of the whole hybrid frame of `rvx bench paper` (Colin27 brain + translucent
// head surface, 360x360, grid), for profiling one face count at a time. Needs mricron-data and
// the head-mesh cache (built on first use). Built with RVX_BUILD_BENCHMARKS, never run by ctest.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>

#include "bench/head_mesh.h"
#include "bench/paper_scene.h"
#include "io/volume_io.h"
#include "render/caster.h"
#include "render/frame_cache.h"
#include "render/surface/prepared_faces.h"

namespace {

const rvx::Volume& brain() {
  static const rvx::Volume v = [] {
    auto full = rvx::read_volume_file(rvx::kColinBrain);
    return full ? rvx::crop_to_nonzero(*full) : rvx::Volume{};
  }();
  return v;
}

const rvx::TriangleMesh* head(std::size_t faces) {
  static std::map<std::size_t, rvx::TriangleMesh> meshes;
  if (!meshes.count(faces)) {
    auto m = rvx::cached_head_meshes(rvx::kColinHead, {}, {faces});
    if (!m) return nullptr;
    meshes[faces] = std::move(m->front());
  }
  return &meshes[faces];
}

// range(0): head faces; range(1): cells (0: heuristic).
void BM_PaperFrame(benchmark::State& state) {
  const rvx::TriangleMesh* mesh = head(std::size_t(state.range(0)));
  if (!mesh || brain().geometry.voxel_count() == 0) {
    state.SkipWithError("Colin27 (mricron-data) not found");
    return;
  }
  const rvx::Scene scene = rvx::paper_bench_scene(brain(), *mesh);
  const rvx::Camera cam = rvx::paper_bench_camera(scene);
  const rvx::PreparedFaces prepared = rvx::prepare_faces(scene.meshes);
  rvx::FrameCache cache;
  rvx::RenderSettings s;
  s.cells = int(state.range(1));
  // RVX_THREADS=1: one worker, for callgrind's instruction counts.
  if (const char* t = std::getenv("RVX_THREADS")) s.threads = std::atoi(t);
  s.prepared_faces = &prepared;
  s.cache = &cache;
  rvx::Image img;
  rvx::RenderStats last;
  for (auto _ : state) {
    auto st = rvx::render(scene, cam, s, img);
    if (!st) {
      state.SkipWithError(st.error().c_str());
      return;
    }
    last = *st;
  }
  state.counters["faces"] = double(last.faces);
  state.counters["cells"] = double(last.cells);
  state.counters["preprocess_ms"] = last.preprocess_ms;
  state.counters["geometry_ms"] = last.geometry_ms;
  state.counters["pixel_rect_tests"] = double(last.pixel_rect_tests);
  state.counters["ray_face_tests"] = double(last.ray_face_tests);
  state.counters["intercepted"] = double(last.intercepted_faces);
  state.counters["samples"] = double(last.samples);
  state.counters["skipped"] = double(last.samples_skipped);
  state.counters["rays"] = double(last.rays);
  state.counters["ert"] = double(last.rays_terminated_early);
}

BENCHMARK(BM_PaperFrame)
    ->Args({9184, 1024})->Args({9184, 0})->Args({1000000, 0})->Args({1000000, 1024})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
