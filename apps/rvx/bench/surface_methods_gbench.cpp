// Google Benchmark for the surface methods alone (no volume, no files): a closed sphere of a
// given face count seen at 360x360, every frame ray collecting its sorted hits. Built with
// RVX_BUILD_BENCHMARKS, never run by ctest.
#include <benchmark/benchmark.h>

#include <cmath>

#include "render/frame_cache.h"
#include "bench/surface_pass.h"

namespace {

rvx::Scene sphere_scene(int faces) {
  // A UV sphere has 2 * slices * (stacks - 1) faces; slices = 2 * stacks.
  const int stacks = std::max(3, int(std::lround(std::sqrt(faces / 4.0))));
  rvx::Scene s;
  s.meshes.push_back(rvx::make_sphere({0, 0, 0}, 80.0, stacks, 2 * stacks));
  return s;
}

template <rvx::SurfaceMethod M, rvx::IntersectTest T>
void BM_SurfacePass(benchmark::State& state) {
  const rvx::Scene scene = sphere_scene(int(state.range(0)));
  rvx::Camera cam;
  cam.width = cam.height = 360;
  cam.azimuth_deg = 20;
  cam.elevation_deg = 10;
  const rvx::FrameRays rays = rvx::frame_rays(scene, cam, M == rvx::SurfaceMethod::brute ? 16 : 1);
  rvx::SurfacePassResult r;
  rvx::FrameCache cache;  // the buffers an application keeps across frames
  for (auto _ : state) {
    r = rvx::surface_pass(scene, rays, M, T, 0, 0, nullptr, &cache);
    benchmark::DoNotOptimize(r.counters.intercepted_faces);
  }
  state.counters["faces"] = double(scene.meshes[0].triangles.size());
  state.counters["rays"] = double(r.rays);
  state.counters["ray_face_tests"] = double(r.counters.ray_face_tests);
  state.counters["preprocess_ms"] = r.faces_ms + r.preprocess_ms;
}

using rvx::IntersectTest;
using rvx::SurfaceMethod;
BENCHMARK(BM_SurfacePass<SurfaceMethod::brute, IntersectTest::badouel>)->Arg(564)->Arg(9184)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SurfacePass<SurfaceMethod::rects, IntersectTest::badouel>)->Arg(564)->Arg(9184)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SurfacePass<SurfaceMethod::grid, IntersectTest::badouel>)->Arg(564)->Arg(9184)->Arg(150000)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SurfacePass<SurfaceMethod::grid, IntersectTest::watertight>)->Arg(9184)->Arg(1000000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
