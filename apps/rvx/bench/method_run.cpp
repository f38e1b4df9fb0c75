#include "bench/method_run.h"

#include <algorithm>
#include <cmath>

#include "bench/surface_pass.h"
#include "render/timing.h"

namespace rvx {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

SceneFaces::SceneFaces(const Scene& scene) {
  const auto t = Clock::now();
  faces = prepare_faces(scene.meshes);
  prepare_ms = ms_since(t);
}

MethodRunner::MethodRunner(const RenderSettings& settings, int fast_repetitions, int slow_repetitions)
    : settings_(settings), fast_repetitions_(fast_repetitions), slow_repetitions_(slow_repetitions) {}

MethodRun MethodRunner::run(const Scene& scene, const Camera& cam, const MethodRunOptions& o) {
  const SceneFaces own = o.faces ? SceneFaces{} : SceneFaces(scene);
  const SceneFaces& sf = o.faces ? *o.faces : own;
  const PreparedFaces& prepared = sf.faces;
  const SurfaceMethod method = o.method;
  const MethodRun* grid_ref = o.grid_reference;
  MethodRun r;
  r.faces_prepare_ms = sf.prepare_ms;
  r.method = to_string(method);
  const std::uint64_t faces = [&] {
    std::uint64_t n = 0;
    for (const auto& m : scene.meshes) n += m.triangles.size();
    return n;
  }();
  const FrameRays all = frame_rays(scene, cam, 1);
  const double work = method == SurfaceMethod::grid ? 0.0 : double(all.total_rays) * double(faces);
  int stride = 1;
  if (work > o.sample_above_tests) stride = int(std::ceil(work / o.sample_above_tests));
  r.sampled = stride > 1;
  r.stride = stride;
  const int reps = o.repetitions > 0 ? o.repetitions
                   : (method == SurfaceMethod::grid || work < 2e8) ? fast_repetitions_ : slow_repetitions_;
  int pass_stride = stride;
  if (!r.sampled && work > o.sample_pass_above_tests) pass_stride = int(std::ceil(work / o.sample_pass_above_tests));
  RenderSettings s = settings_;
  s.method = method;
  s.cells = o.cells;
  s.prepared_faces = &prepared;
  FrameCache& cache = caches_[scene.volume ? std::visit([](const auto& v) -> const void* { return v.data(); },
                                                         scene.volume->voxels)
                                            : nullptr];
  s.cache = &cache;
  if (!r.sampled) {
    std::vector<double> totals, pre, cpu;
    for (int i = 0; i < reps; ++i) {
      Image img;
      auto st = render(scene, cam, s, img);
      if (!st) continue;
      totals.push_back(st->render_ms);
      pre.push_back(st->preprocess_ms);
      cpu.push_back(st->geometry_ms);
      r.rays = st->rays;
      r.pixel_rect_tests = st->pixel_rect_tests;
      r.ray_face_tests = st->ray_face_tests;
      r.intercepted = st->intercepted_faces;
      r.cells = st->cells;
      r.samples = st->samples;
    }
    r.total_ms = median(totals);
    r.frame_preprocess_ms = median(pre);
    r.caster_geometry_cpu_ms = median(cpu);
  }
  const FrameRays sample = pass_stride > 1 ? frame_rays(scene, cam, pass_stride) : all;
  r.pass_stride = pass_stride;
  std::vector<double> geo, pre, tr;
  SurfacePassResult last;
  for (int i = 0; i < reps; ++i) {
    last = surface_pass(scene, sample, method, settings_.intersect, o.cells, settings_.threads, &prepared, &cache);
    const double scale = double(all.total_rays) / double(std::max<std::size_t>(sample.rays.size(), 1));
    geo.push_back(last.faces_ms + last.preprocess_ms + last.trace_ms * scale);
    pre.push_back(last.faces_ms + last.preprocess_ms);
    tr.push_back(last.trace_ms * scale);
  }
  r.repetitions = reps;
  r.geometry_ms = median(geo);
  r.preprocess_ms = median(pre);
  r.trace_ms = median(tr);
  if (r.sampled) {
    // Brute force's and rects' own counts are exact by definition; the rest are the grid's.
    r.rays = all.total_rays;
    r.ray_face_tests = method == SurfaceMethod::brute ? all.total_rays * faces : (grid_ref ? grid_ref->ray_face_tests : 0);
    r.pixel_rect_tests = method == SurfaceMethod::rects ? all.total_rays * faces : 0;
    r.intercepted = grid_ref ? grid_ref->intercepted : 0;
    if (grid_ref) r.total_ms = grid_ref->total_ms - grid_ref->trace_ms + r.trace_ms;
  }
  return r;
}

MethodRun median_run(const std::vector<MethodRun>& v) {
  MethodRun r = v.front();
  auto med = [&](double MethodRun::*field) {
    std::vector<double> x;
    for (const auto& e : v) x.push_back(e.*field);
    r.*field = median(x);
  };
  med(&MethodRun::total_ms);
  med(&MethodRun::frame_preprocess_ms);
  med(&MethodRun::caster_geometry_cpu_ms);
  med(&MethodRun::faces_prepare_ms);
  med(&MethodRun::geometry_ms);
  med(&MethodRun::preprocess_ms);
  med(&MethodRun::trace_ms);
  r.repetitions = int(v.size());
  return r;
}

}  // namespace rvx
