#include "bench/paper_bench.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>
#include <thread>

#include "bench/closed_mesh_rays.h"
#include "bench/embree_all_hits.h"
#include "bench/head_mesh.h"
#include "bench/surface_pass.h"
#include "io/volume_io.h"
#include "render/caster.h"
#include "render/frame_cache.h"
#include "render/surface/prepared_faces.h"

namespace rvx {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The paper's figures (Pentium II 300 MHz), seconds and counts.
struct PaperRow {
  double total_s, geometry_s;
  double pixel_rect_tests, ray_face_tests, intercepted;
};
const std::map<std::string, PaperRow> kPaperTable1 = {
    {"brute", {1754.6, 1742.2, -1, 1043449344, 166642}},
    {"rects", {103.3, 91.0, 1043449344, 873061, 166642}},
    {"grid", {14.7, 3.1, 3632535, 873061, 166642}},
};
const std::map<std::string, std::map<std::size_t, double>> kPaperTable2 = {
    {"brute", {{564, 76.7}, {2296, 297.8}, {9184, 1754.6}}},
    {"rects", {{564, 19.0}, {2296, 30.6}, {9184, 103.3}}},
    {"grid", {{564, 13.5}, {2296, 14.0}, {9184, 14.7}}},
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

json to_json(const MethodRun& r) {
  return {{"method", r.method},          {"sampled", r.sampled},
          {"ray_stride", r.stride},      {"geometry_pass_ray_stride", r.pass_stride},
          {"total_ms", r.total_ms},
          {"frame_preprocess_ms", r.frame_preprocess_ms},
          {"caster_geometry_cpu_ms", r.caster_geometry_cpu_ms},
          {"geometry_ms", r.geometry_ms}, {"preprocess_ms", r.preprocess_ms},
          {"faces_prepare_once_ms", r.faces_prepare_ms},
          {"trace_ms", r.trace_ms},      {"rays", r.rays},
          {"pixel_rect_tests", r.pixel_rect_tests}, {"ray_face_tests", r.ray_face_tests},
          {"intercepted_faces", r.intercepted},     {"cells", r.cells},
          {"samples", r.samples},        {"repetitions", r.repetitions}};
}

// A scene's faces prepared once (view-independent) and how long that took.
struct SceneFaces {
  PreparedFaces faces;
  double prepare_ms = 0.0;
  SceneFaces() = default;
  explicit SceneFaces(const Scene& scene) {
    const auto t = Clock::now();
    faces = prepare_faces(scene.meshes);
    prepare_ms = ms_since(t);
  }
};

struct Bench {
  const PaperBenchOptions& opt;
  std::ostream& out;
  std::ostream& log;
  int reps_fast, reps_slow;
  RenderSettings settings;
  // Per volume, kept across frames as an application keeps them: the empty-space bricks (rebuilt
  // only when the volume or the tables' transparency changes) and the surface buffers.
  std::map<const void*, FrameCache> caches;

  // Full hybrid frames and the surface pass, medians of `reps`. When the brute or rects geometry
  // would exceed `budget_tests` pixel/face tests, it is timed on a sample of rays and scaled; the
  // total is then the grid frame's volume part plus the scaled geometry (labelled).
  // `scene_faces`: the scene's faces prepared once by a caller that runs it many times; null:
  // prepared here.
  MethodRun run(const Scene& scene, const Camera& cam, SurfaceMethod method, int cells,
                const MethodRun* grid_ref, double budget_tests, int reps_override = 0,
                double pass_budget = 0.0, const SceneFaces* scene_faces = nullptr) {
    // The faces are prepared once per scene (world positions, planes: view-independent), as an
    // application rendering many frames of one scene does; the time is reported on its own.
    const SceneFaces own = scene_faces ? SceneFaces{} : SceneFaces(scene);
    const SceneFaces& sf = scene_faces ? *scene_faces : own;
    const PreparedFaces& prepared = sf.faces;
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
    if (work > budget_tests) stride = int(std::ceil(work / budget_tests));
    r.sampled = stride > 1;
    r.stride = stride;
    const int reps = reps_override > 0 ? reps_override
                     : (method == SurfaceMethod::grid || work < 2e8) ? reps_fast : reps_slow;
    // The geometry-only pass may be sampled on its own (--quick) while the frame is whole.
    int pass_stride = stride;
    if (!r.sampled && pass_budget > 0.0 && work > pass_budget) pass_stride = int(std::ceil(work / pass_budget));
    RenderSettings s = settings;
    s.method = method;
    s.cells = cells;
    s.prepared_faces = &prepared;
    FrameCache& cache = caches[scene.volume ? std::visit([](const auto& v) -> const void* { return v.data(); },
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
      last = surface_pass(scene, sample, method, settings.intersect, cells, settings.threads, &prepared, &cache);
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
      // Counts: brute and rects are exact by definition; intercepted and rects' face tests equal
      // the grid's (asserted by the tests), taken from the reference run.
      r.rays = all.total_rays;
      r.ray_face_tests = method == SurfaceMethod::brute ? all.total_rays * faces : (grid_ref ? grid_ref->ray_face_tests : 0);
      r.pixel_rect_tests = method == SurfaceMethod::rects ? all.total_rays * faces : 0;
      r.intercepted = grid_ref ? grid_ref->intercepted : 0;
      if (grid_ref) r.total_ms = grid_ref->total_ms - grid_ref->trace_ms + r.trace_ms;
    }
    return r;
  }
};

// Per-field medians of single-repetition runs; counts are the same in every repetition.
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

std::string fmt(double v, int prec = 1) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(prec) << v;
  return o.str();
}

std::string count(double v) {
  if (v < 0) return "-";
  std::string s = std::to_string(std::uint64_t(std::llround(v)));
  for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), ",");
  return s;
}

std::string cell(const std::string& s, int w) {
  std::string r = s;
  while (int(r.size()) < w) r = " " + r;
  return r;
}

}  // namespace

Volume crop_to_nonzero(const Volume& v) {
  const auto& g = v.geometry;
  glm::ivec3 lo = g.dims, hi(-1);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
        if (v.value(i, j, k) != 0.0) {
          lo = glm::min(lo, glm::ivec3(i, j, k));
          hi = glm::max(hi, glm::ivec3(i, j, k));
        }
  if (hi.x < 0) return v;
  Volume out;
  out.modality = v.modality;
  out.geometry = g;
  out.geometry.dims = hi - lo + 1;
  out.geometry.origin_mm = g.index_to_world(glm::dvec3(lo));
  std::visit(
      [&](const auto& src) {
        using T = typename std::decay_t<decltype(src)>::value_type;
        std::vector<T> dst(out.geometry.voxel_count());
        for (int k = 0; k < out.geometry.dims.z; ++k)
          for (int j = 0; j < out.geometry.dims.y; ++j)
            for (int i = 0; i < out.geometry.dims.x; ++i)
              dst[out.geometry.linear_index(i, j, k)] = src[g.linear_index(i + lo.x, j + lo.y, k + lo.z)];
        out.voxels = std::move(dst);
      },
      v.voxels);
  return out;
}

Scene paper_bench_scene(const Volume& brain, const TriangleMesh& head) {
  Scene s;
  s.volume = brain;
  // T1 brain: grey matter faint, white matter dense; opacity per mm.
  s.transfer_function.opacity_unit_distance_mm = 1.0;
  s.transfer_function.points = {{0.0, {0, 0, 0, 0}},          {30.0, {0.8f, 0.55f, 0.45f, 0.0f}},
                                {60.0, {0.85f, 0.6f, 0.5f, 0.05f}}, {90.0, {0.95f, 0.85f, 0.75f, 0.3f}},
                                {120.0, {1, 0.97f, 0.9f, 0.6f}},     {255.0, {1, 1, 1, 0.8f}}};
  TriangleMesh m = head;
  m.rgba = {0.95f, 0.78f, 0.65f, 0.3f};
  s.meshes.push_back(std::move(m));
  return s;
}

Camera paper_bench_camera(const Scene& scene) {
  Camera cam;
  cam.width = cam.height = 360;
  // Zoom so the frame casts about as many rays as the paper's (its brute-force count / faces).
  const double paper_rays = 1043449344.0 / 9184.0;
  for (int i = 0; i < 4; ++i) {
    const double n = double(frame_rays(scene, cam, 1 << 30).total_rays);
    cam.zoom *= std::sqrt(paper_rays / std::max(n, 1.0)) * (i == 3 ? 0.999 : 1.0);
  }
  return cam;
}

Result<std::string> run_paper_bench(const PaperBenchOptions& opt, std::ostream& out, std::ostream& log) {
  const auto bench_start = Clock::now();
  json J;
  J["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()}};
  J["quick"] = opt.quick;

  // --- Data ---------------------------------------------------------------------------------
  auto t0 = Clock::now();
  auto brain_full = read_volume_file(opt.data_dir + "/ch2bet.nii.gz");
  if (!brain_full) return Error{brain_full.error()};
  Volume brain = crop_to_nonzero(*brain_full);
  const std::vector<std::size_t> paper_faces = {564, 2296, 9184};
  std::vector<std::size_t> all_faces = paper_faces;
  if (!opt.quick) all_faces.insert(all_faces.end(), {36000, 150000, 1000000});
  std::string mesh_log;
  auto heads = cached_head_meshes(opt.data_dir + "/ch2.nii.gz", {}, all_faces, &mesh_log);
  if (!heads) return Error{heads.error()};
  log << mesh_log;
  const double data_ms = ms_since(t0);
  J["data"] = {{"brain", opt.data_dir + "/ch2bet.nii.gz"},
               {"brain_dims", {brain.geometry.dims.x, brain.geometry.dims.y, brain.geometry.dims.z}},
               {"head", opt.data_dir + "/ch2.nii.gz"},
               {"mesh_cache", head_mesh_cache_dir()},
               {"load_ms", data_ms}};
  out << "Data: brain " << brain.geometry.dims.x << "x" << brain.geometry.dims.y << "x" << brain.geometry.dims.z
      << " voxels (ch2bet cropped to its non-zero box; the paper: 102x161x175), head meshes";
  for (const auto& h : *heads) {
    out << " " << h.triangles.size();
    J["data"]["head_faces"].push_back(h.triangles.size());
  }
  out << " faces (loaded in " << fmt(data_ms / 1000.0, 1) << " s)\n";

  auto make_scene = [&](const TriangleMesh& head) { return paper_bench_scene(brain, head); };

  // Repetitions: the grid frames (tens of ms) get many, so their medians hold on a shared,
  // noisy machine; brute force at the larger sizes (seconds a frame) gets few.
  Bench b{opt, out, log, opt.quick ? 5 : 9, opt.quick ? 1 : 2, {}, {}};
  b.settings.threads = opt.threads;
  b.settings.intersect = IntersectTest::badouel;  // as the paper
  const Camera cam = paper_bench_camera(make_scene((*heads)[0]));
  const int paper_cells = 1024;
  J["camera"] = {{"zoom", cam.zoom}, {"azimuth_deg", cam.azimuth_deg}, {"elevation_deg", cam.elevation_deg},
                 {"projection", "parallel"}};

  // --- Tables 1 and 2 ------------------------------------------------------------------------
  std::map<std::size_t, std::map<std::string, MethodRun>> runs;
  const double budget = 1.2e9;  // paper sizes: brute force is timed whole (1e9 tests at 9,184)
  // Repetitions interleave the face counts and the methods (grid, rects, brute for 564, then for
  // 2,296, ...), so that a change in the machine's load during the bench favours none of them;
  // medians per method and face count.
  {
    std::vector<Scene> scenes;
    std::vector<SceneFaces> faces_of;
    std::vector<double> frame_rays_n;
    for (std::size_t i = 0; i < paper_faces.size(); ++i) {
      scenes.push_back(make_scene((*heads)[i]));
      faces_of.emplace_back(scenes.back());
      frame_rays_n.push_back(double(frame_rays(scenes.back(), cam, 1 << 30).total_rays));
    }
    const double pass_budget = opt.quick ? 3e8 : 0.0;
    std::map<std::size_t, std::map<std::string, std::vector<MethodRun>>> reps;
    for (int rep = 0; rep < b.reps_fast; ++rep) {
      log << "360x360, paper sizes, repetition " << rep + 1 << " of " << b.reps_fast << " ...\n" << std::flush;
      // Grid frames (tens of ms) three times per repetition, round robin over the sizes: their
      // differences (Table 2's growth) are a few ms, so they get the most samples.
      for (int g = 0; g < 3; ++g)
        for (std::size_t i = 0; i < paper_faces.size(); ++i)
          reps[paper_faces[i]]["grid"].push_back(
              b.run(scenes[i], cam, SurfaceMethod::grid, paper_cells, nullptr, budget, 1, 0.0, &faces_of[i]));
      for (std::size_t i = 0; i < paper_faces.size(); ++i) {
        auto& r = reps[paper_faces[i]];
        const MethodRun grid = r["grid"].back();
        const bool slow = frame_rays_n[i] * double(paper_faces[i]) >= 2e8;
        if (rep < b.reps_slow || !slow) {
          r["rects"].push_back(b.run(scenes[i], cam, SurfaceMethod::rects, paper_cells, &grid, budget, 1, pass_budget, &faces_of[i]));
          r["brute"].push_back(b.run(scenes[i], cam, SurfaceMethod::brute, paper_cells, &grid, budget, 1, pass_budget, &faces_of[i]));
        }
      }
    }
    for (auto& [f, ms] : reps)
      for (auto& [m, v] : ms) runs[f][m] = median_run(v);
  }

  const auto& t1 = runs[9184];
  out << "\nTable 1: 9,184 faces, 360x360, 1,024 cells. Ours (this machine, "
      << std::thread::hardware_concurrency() << " threads) beside the paper (Pentium II 300 MHz)\n";
  out << cell("", 26) << cell("brute", 16) << cell("paper", 15) << cell("rects", 16) << cell("paper", 15)
      << cell("grid", 16) << cell("paper", 15) << "\n";
  auto row = [&](const char* name, auto ours, auto paper) {
    out << cell(name, 26);
    for (const char* m : {"brute", "rects", "grid"}) out << cell(ours(t1.at(m)), 16) << cell(paper(kPaperTable1.at(m)), 15);
    out << "\n";
  };
  row("total time", [](const MethodRun& r) { return fmt(r.total_ms, 1) + " ms"; },
      [](const PaperRow& p) { return fmt(p.total_s, 1) + " s"; });
  row("geometry only", [](const MethodRun& r) { return fmt(r.geometry_ms, 2) + (r.pass_stride > 1 ? " ms*" : " ms"); },
      [](const PaperRow& p) { return fmt(p.geometry_s, 1) + " s"; });
  row("geometry share", [](const MethodRun& r) { return fmt(100.0 * r.geometry_ms / r.total_ms, 1) + " %"; },
      [](const PaperRow& p) { return fmt(100.0 * p.geometry_s / p.total_s, 1) + " %"; });
  row("pixel x rect tests", [](const MethodRun& r) { return r.method == "brute" ? std::string("-") : count(double(r.pixel_rect_tests)); },
      [](const PaperRow& p) { return count(p.pixel_rect_tests); });
  row("ray x face tests", [](const MethodRun& r) { return count(double(r.ray_face_tests)); },
      [](const PaperRow& p) { return count(p.ray_face_tests); });
  row("intercepted faces", [](const MethodRun& r) { return count(double(r.intercepted)); },
      [](const PaperRow& p) { return count(p.intercepted); });
  const MethodRun& bt = t1.at("brute");
  row("speed-up total", [&](const MethodRun& r) { return fmt(bt.total_ms / r.total_ms, 1) + "x"; },
      [&](const PaperRow& p) { return fmt(kPaperTable1.at("brute").total_s / p.total_s, 1) + "x"; });
  row("speed-up geometry", [&](const MethodRun& r) { return fmt(bt.geometry_ms / r.geometry_ms, 1) + "x"; },
      [&](const PaperRow& p) { return fmt(kPaperTable1.at("brute").geometry_s / p.geometry_s, 1) + "x"; });
  if (t1.at("brute").pass_stride > 1)
    out << "  (* geometry timed on every " << t1.at("brute").pass_stride << "th ray and scaled, --quick)\n";
  out << cell("faces prep (once/scene)", 26) << "  " << fmt(t1.at("grid").faces_prepare_ms, 2) << " ms, not in the frame\n";
  out << cell("rays cast / skipped", 26) << "  " << count(double(t1.at("grid").rays)) << " / "
      << count(double(360 * 360 - t1.at("grid").rays)) << " (the paper's brute count implies "
      << count(1043449344.0 / 9184.0) << " rays)\n";

  out << "\nTable 2: total time per frame, 360x360, 1,024 cells (ours ms | paper s)\n";
  out << cell("faces", 10);
  for (const char* m : {"brute", "rects", "grid"}) out << cell(m, 14) << cell("paper", 10);
  out << "\n";
  for (std::size_t f : paper_faces) {
    out << cell(count(double(f)), 10);
    for (const char* m : {"brute", "rects", "grid"})
      out << cell(fmt(runs[f][m].total_ms, 1) + " ms", 14) << cell(fmt(kPaperTable2.at(m).at(f), 1) + " s", 10);
    out << "\n";
  }
  out << cell("growth", 10);
  for (const char* m : {"brute", "rects", "grid"}) {
    const double g = 100.0 * (runs[9184][m].total_ms / runs[564][m].total_ms - 1.0);
    const double p = 100.0 * (kPaperTable2.at(m).at(9184) / kPaperTable2.at(m).at(564) - 1.0);
    out << cell(fmt(g, 0) + " %", 14) << cell(fmt(p, 0) + " %", 10);
  }
  out << "   (564 -> 9,184 faces)\n";

  for (const auto& [f, ms] : runs)
    for (const auto& [m, r] : ms) {
      json j = to_json(r);
      j["faces"] = f;
      j["viewport"] = 360;
      if (kPaperTable2.count(m) && kPaperTable2.at(m).count(f)) j["paper_total_s"] = kPaperTable2.at(m).at(f);
      if (f == 9184) {
        j["paper_geometry_s"] = kPaperTable1.at(m).geometry_s;
        j["paper_ray_face_tests"] = kPaperTable1.at(m).ray_face_tests;
        j["paper_pixel_rect_tests"] = kPaperTable1.at(m).pixel_rect_tests;
        j["paper_intercepted_faces"] = kPaperTable1.at(m).intercepted;
      }
      J["paper_runs"].push_back(j);
    }

  // --- Embree on the same rays ---------------------------------------------------------------
  auto embree_row = [&](const Scene& scene, const Camera& c) -> json {
    if (!embree_available()) return nullptr;
    const FrameRays fr = frame_rays(scene, c, 1);
    std::vector<double> build, trace;
    EmbreeAllHitsResult last;
    for (int i = 0; i < b.reps_fast; ++i) {
      last = embree_all_hits(scene.meshes, fr.rays, opt.threads);
      build.push_back(last.build_ms);
      trace.push_back(last.trace_ms);
    }
    return {{"build_ms", median(build)}, {"trace_ms", median(trace)}, {"hits", last.hits}, {"rays", fr.rays.size()}};
  };

  out << "\nEmbree 3 all hits (intersect filter records and rejects every hit) on the same rays, 360x360\n";
  out << cell("faces", 10) << cell("BVH build", 12) << cell("trace", 12) << cell("hits", 12) << cell("grid geometry", 16)
      << cell("grid trace", 12) << cell("grid hits", 12) << cell("grid(heur) geom", 17) << cell("cell px", 9) << "\n";
  std::map<std::size_t, json> embree_by_faces;
  std::map<std::size_t, MethodRun> heur_by_faces;
  std::map<std::size_t, double> grid1024_geometry_beside_embree;
  for (std::size_t i = 0; i < paper_faces.size(); ++i) {
    const Scene scene = make_scene((*heads)[i]);
    // Embree, grid with 1,024 cells and grid with heuristic cells (the default) on the same
    // rays, repetitions interleaved.
    const FrameRays fr = frame_rays(scene, cam, 1);
    const PreparedFaces prepared = prepare_faces(scene.meshes);
    FrameCache cache;
    std::vector<double> e_build, e_trace, g_geo, g_trace, h_geo;
    EmbreeAllHitsResult elast;
    SurfacePassResult glast, hlast;
    for (int k = 0; k < b.reps_fast; ++k) {
      if (embree_available()) {
        elast = embree_all_hits(scene.meshes, fr.rays, opt.threads);
        e_build.push_back(elast.build_ms);
        e_trace.push_back(elast.trace_ms);
      }
      glast = surface_pass(scene, fr, SurfaceMethod::grid, b.settings.intersect, paper_cells, opt.threads, &prepared, &cache);
      g_geo.push_back(glast.preprocess_ms + glast.trace_ms);
      g_trace.push_back(glast.trace_ms);
      hlast = surface_pass(scene, fr, SurfaceMethod::grid, b.settings.intersect, 0, opt.threads, &prepared, &cache);
      h_geo.push_back(hlast.preprocess_ms + hlast.trace_ms);
    }
    MethodRun h;
    h.method = "grid";
    h.geometry_ms = median(h_geo);
    h.cells = hlast.cells;
    h.intercepted = hlast.counters.intercepted_faces;
    h.pixel_rect_tests = hlast.counters.pixel_rect_tests;
    h.ray_face_tests = hlast.counters.ray_face_tests;
    h.rays = hlast.rays;
    h.repetitions = b.reps_fast;
    heur_by_faces[paper_faces[i]] = h;
    {
      json j = to_json(h);
      j["faces"] = paper_faces[i];
      j["viewport"] = 360;
      j["heuristic_cells"] = true;
      j["geometry_pass_only"] = true;
      J["paper_runs_heuristic_cells"].push_back(j);
    }
    const double g_geometry = median(g_geo), g_tr = median(g_trace);
    grid1024_geometry_beside_embree[paper_faces[i]] = g_geometry;
    const double cell_px = std::sqrt(360.0 * 360.0 / double(std::max<std::uint64_t>(h.cells, 1)));
    if (!embree_available()) {
      out << cell(count(double(paper_faces[i])), 10) << "  (Embree not built in)\n";
      continue;
    }
    json e = {{"build_ms", median(e_build)}, {"trace_ms", median(e_trace)}, {"hits", elast.hits},
              {"rays", fr.rays.size()}, {"faces", paper_faces[i]}, {"viewport", 360},
              {"grid1024_geometry_ms", g_geometry}, {"grid_heuristic_geometry_ms", h.geometry_ms}};
    embree_by_faces[paper_faces[i]] = e;
    out << cell(count(double(paper_faces[i])), 10) << cell(fmt(median(e_build), 2) + " ms", 12)
        << cell(fmt(median(e_trace), 2) + " ms", 12) << cell(count(double(elast.hits)), 12)
        << cell(fmt(g_geometry, 2) + " ms", 16) << cell(fmt(g_tr, 2) + " ms", 12)
        << cell(count(double(glast.counters.intercepted_faces)), 12) << cell(fmt(h.geometry_ms, 2) + " ms", 17)
        << cell(fmt(cell_px, 1), 9) << "\n";
    J["embree"].push_back(e);
  }

  // --- Beyond the paper ----------------------------------------------------------------------
  if (!opt.quick) {
    out << "\nBeyond the paper: grid (cells: heuristic and 1,024), brute and rects timed on a ray sample "
           "where marked '*' (scaled to all rays)\n";
    out << cell("faces", 10) << cell("viewport", 10) << cell("grid total", 12) << cell("grid geom", 11)
        << cell("cells", 8) << cell("heur total", 12) << cell("heur geom", 11) << cell("heur cells", 11)
        << cell("rects geom", 13) << cell("brute geom", 14) << cell("embree b+t", 16) << cell("faces prep", 12) << "\n";
    struct Case {
      std::size_t faces_index;
      int px;
    };
    std::vector<Case> cases;
    for (std::size_t i = 0; i < all_faces.size(); ++i) cases.push_back({i, 360});
    for (int px : {720, 1440}) {
      cases.push_back({2, px});
      cases.push_back({all_faces.size() - 1, px});
    }
    for (const Case& c : cases) {
      const std::size_t f = all_faces[c.faces_index];
      const Scene scene = make_scene((*heads)[c.faces_index]);
      Camera cc = cam;
      cc.width = cc.height = c.px;
      log << c.px << "x" << c.px << ", " << f << " faces ...\n" << std::flush;
      // Keep the paper's cell size (360/32 px) on larger viewports: 1,024 cells per 360x360.
      const int cells = paper_cells * (c.px / 360) * (c.px / 360);
      const int reps = c.px == 360 ? 3 : (c.px == 720 ? 2 : 1);
      MethodRun grid = (c.px == 360 && runs.count(f)) ? runs[f]["grid"] : b.run(scene, cc, SurfaceMethod::grid, cells, nullptr, 0, reps);
      MethodRun heur = b.run(scene, cc, SurfaceMethod::grid, 0, nullptr, 0, reps);
      const double sample_budget = 5e7;
      MethodRun rects = (c.px == 360 && runs.count(f)) ? runs[f]["rects"] : b.run(scene, cc, SurfaceMethod::rects, cells, &grid, sample_budget, 1);
      MethodRun brute = (c.px == 360 && runs.count(f)) ? runs[f]["brute"] : b.run(scene, cc, SurfaceMethod::brute, cells, &grid, sample_budget, 1);
      json e = embree_row(scene, cc);
      out << cell(count(double(f)), 10) << cell(std::to_string(c.px), 10) << cell(fmt(grid.total_ms, 1), 12)
          << cell(fmt(grid.geometry_ms, 2), 11) << cell(count(double(grid.cells)), 8) << cell(fmt(heur.total_ms, 1), 12)
          << cell(fmt(heur.geometry_ms, 2), 11) << cell(count(double(heur.cells)), 11)
          << cell(fmt(rects.geometry_ms, 1) + (rects.sampled ? "*" : " "), 13)
          << cell(fmt(brute.geometry_ms, 1) + (brute.sampled ? "*" : " "), 14)
          << cell(e.is_null() ? std::string("-") : fmt(e["build_ms"].get<double>(), 1) + "+" + fmt(e["trace_ms"].get<double>(), 1), 16)
          << cell(fmt(grid.faces_prepare_ms, 1), 12) << "\n";
      for (const MethodRun* r : {&grid, &heur, &rects, &brute}) {
        json j = to_json(*r);
        j["faces"] = f;
        j["viewport"] = c.px;
        j["heuristic_cells"] = (r == &heur);
        J["beyond_runs"].push_back(j);
      }
      if (!e.is_null()) {
        e["faces"] = f;
        e["viewport"] = c.px;
        J["embree"].push_back(e);
      }
    }
    out << "(times in ms; geometry = projection, rectangles, cells + tracing every ray's hits; faces prep =\n"
           " prepare_faces, view-independent, once per scene and not part of a frame)\n";

    // The 9,184 -> 1M growth from frames measured side by side: repetitions interleave the two
    // sizes and both cell choices, so a change in the machine's load favours neither size.
    out << "\nGrowth 9,184 -> 1M faces, 360x360 (grid frames interleaved, medians of " << 2 * b.reps_fast << ")\n";
    out << cell("cells", 12) << cell("9,184 f", 12) << cell("1M f", 12) << cell("growth", 10) << "\n";
    const Scene s9 = make_scene((*heads)[2]), s1m = make_scene((*heads)[all_faces.size() - 1]);
    const SceneFaces f9(s9), f1m(s1m);  // once, not per repetition (1M faces: ~0.1 s each)
    std::map<int, std::vector<MethodRun>> r9, r1m;
    for (int rep = 0; rep < 2 * b.reps_fast; ++rep) {
      log << "growth 9,184 -> 1M, repetition " << rep + 1 << " of " << 2 * b.reps_fast << " ...\n" << std::flush;
      for (int cells : {0, paper_cells}) {
        r9[cells].push_back(b.run(s9, cam, SurfaceMethod::grid, cells, nullptr, 0, 1, 0.0, &f9));
        r1m[cells].push_back(b.run(s1m, cam, SurfaceMethod::grid, cells, nullptr, 0, 1, 0.0, &f1m));
      }
    }
    for (int cells : {0, paper_cells}) {
      const MethodRun a = median_run(r9[cells]), z = median_run(r1m[cells]);
      const double growth = 100.0 * (z.total_ms / a.total_ms - 1.0);
      out << cell(cells == 0 ? "heuristic" : count(double(cells)), 12) << cell(fmt(a.total_ms, 1) + " ms", 12)
          << cell(fmt(z.total_ms, 1) + " ms", 12) << cell(fmt(growth, 1) + " %", 10) << "\n";
      J["growth_9184_to_1m"].push_back({{"cells", cells}, {"heuristic_cells", cells == 0},
                                        {"total_ms_9184", a.total_ms}, {"total_ms_1m", z.total_ms},
                                        {"geometry_ms_9184", a.geometry_ms}, {"geometry_ms_1m", z.geometry_ms},
                                        {"growth_percent", growth}, {"repetitions", a.repetitions}});
    }
  }

  // --- Watertightness --------------------------------------------------------------------------
  out << "\nRays through closed meshes with an odd number of intersections (should be 0)\n";
  out << cell("mesh", 26) << cell("rays", 28) << cell("count", 9) << cell("badouel", 10) << cell("watertight", 12) << "\n";
  const TriangleMesh& head9184 = (*heads)[2];
  const TriangleMesh cube = make_grid_cube(32);
  const TriangleMesh sphere = make_sphere({0.3, -0.2, 0.1}, 50.0, 40, 64);
  struct OddCase {
    std::string mesh, rays;
    const TriangleMesh* m;
    std::vector<FloatRay> r;
  };
  const int random_n = opt.quick ? 5000 : 20000;
  std::vector<OddCase> odd_cases = {
      {"grid cube 32 (12,288 f)", "(a) random", &cube, random_rays_through(cube, random_n, 1)},
      {"grid cube 32 (12,288 f)", "(b) axis rays on vertices", &cube, axis_rays_through_grid_cube(32)},
      {"grid cube 32 (12,288 f)", "(b) at vertices/edges", &cube, rays_at_shared_features(cube, 2)},
      {"sphere (4,992 f)", "(a) random", &sphere, random_rays_through(sphere, random_n, 3)},
      {"sphere (4,992 f)", "(b) at vertices/edges", &sphere, rays_at_shared_features(sphere, 4)},
      {"head " + count(double(head9184.triangles.size())) + " f", "(a) random", &head9184, random_rays_through(head9184, random_n, 5)},
      {"head " + count(double(head9184.triangles.size())) + " f", "(b) at vertices/edges", &head9184, rays_at_shared_features(head9184, 6)},
  };
  for (const auto& oc : odd_cases) {
    const PreparedFaces faces = prepare_faces({*oc.m});
    const OddRayCount bad = count_odd_rays(faces, oc.r, IntersectTest::badouel);
    const OddRayCount wt = count_odd_rays(faces, oc.r, IntersectTest::watertight);
    out << cell(oc.mesh, 26) << cell(oc.rays, 28) << cell(count(double(oc.r.size())), 9) << cell(count(double(bad.odd)), 10)
        << cell(count(double(wt.odd)), 12) << "\n";
    J["odd_rays"].push_back({{"mesh", oc.mesh}, {"rays", oc.rays}, {"count", oc.r.size()},
                             {"boundary_edges", open_edge_count(*oc.m)},
                             {"badouel_odd", bad.odd}, {"watertight_odd", wt.odd},
                             {"badouel_hits", bad.hits}, {"watertight_hits", wt.hits}});
  }
  out << "(head mesh boundary edges: " << open_edge_count(head9184) << "; a closed mesh has none)\n";

  // --- Targets -----------------------------------------------------------------------------------
  out << "\nTargets\n";
  auto target = [&](const std::string& what, double value, double limit, bool below, const std::string& unit) {
    const bool ok = below ? value <= limit : value >= limit;
    out << "  [" << (ok ? "met" : "MISSED") << "] " << what << ": " << fmt(value, 2) << unit << " ("
        << (below ? "<= " : ">= ") << fmt(limit, 2) << unit << ")\n";
    J["targets"].push_back({{"what", what}, {"value", value}, {"limit", limit}, {"met", ok}});
  };
  const MethodRun& g9 = runs[9184]["grid"];
  target("9,184 faces: brute / grid geometry time", runs[9184]["brute"].geometry_ms / g9.geometry_ms, 100.0, false, "x");
  target("9,184 faces: 360x360 hybrid frame with grid", g9.total_ms, 50.0, true, " ms");
  target("grid total growth 564 -> 9,184 faces", 100.0 * (g9.total_ms / runs[564]["grid"].total_ms - 1.0), 10.0, true, " %");
  if (!opt.quick) {
    // From the interleaved growth runs (both sizes measured side by side). The target is the
    // default grid's, whose cells follow the faces; with the paper's fixed 1,024 cells a cell's
    // list, and so every ray's rectangle tests, grows with the face count (shown in the table).
    for (const auto& g : J["growth_9184_to_1m"])
      if (g["heuristic_cells"].get<bool>())
        target("grid (heuristic cells, the default) total growth 9,184 -> 1M faces", g["growth_percent"].get<double>(),
               50.0, true, " %");
  }
  target("9,184 faces: preprocessing share of the grid frame", 100.0 * g9.frame_preprocess_ms / g9.total_ms, 5.0, true, " %");
  if (!embree_by_faces[9184].is_null()) {
    const double et = embree_by_faces[9184]["trace_ms"].get<double>();
    target("9,184 faces: grid, 1,024 cells, geometry (preprocess incl.) / Embree all-hits trace",
           grid1024_geometry_beside_embree[9184] / et, 1.0, true, "x");
    target("9,184 faces: grid, heuristic cells (the default), geometry (preprocess incl.) / Embree all-hits trace",
           heur_by_faces[9184].geometry_ms / et, 1.0, true, "x");
  }
  const double bench_s = ms_since(bench_start) / 1000.0;
  out << "\nbench finished in " << fmt(bench_s, 1) << " s\n";
  J["bench_seconds"] = bench_s;
  return J.dump(2);
}

}  // namespace rvx
