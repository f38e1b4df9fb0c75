#include "bench/peers_bench.h"

#include "bench/machine_load.h"

#include <unistd.h>

#include <tbb/task_arena.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>
#include <thread>

#include "bench/ct_phantom.h"
#include "bench/embree_all_hits.h"
#include "bench/embree_peer.h"
#include "bench/head_mesh.h"
#include "bench/image_compare.h"
#include "bench/vtk_peer.h"
#include "io/png.h"
#include "io/volume_io.h"
#include "render/caster.h"
#include "render/frame_cache.h"
#include "render/surface/prepared_faces.h"
#include "render/tiles.h"
#include "render/timing.h"
#include "render/volume/classification_lut.h"
#include "render/volume/empty_space.h"
#include "scene/classification.h"
#include "scene/huge_pages.h"

namespace rvx {
namespace {

// The refinements `rvx bench peers` times beside our exact frame (RenderSettings::refine_px):
// blocks of 4 at the default tolerance (3 levels: the error hardly grows) and at 12 levels (fast,
// its error still far below VTK's on these cases); RVX_PEERS_REFINE="B:L,B:L..." times those
// instead.
struct PeersRefinement {
  int block = 4;
  double tolerance_levels = RenderSettings().refine_tolerance_levels;
};
std::vector<PeersRefinement> peers_refinements() {
  std::vector<PeersRefinement> out;
  const char* env = std::getenv("RVX_PEERS_REFINE");
  std::string list = env && *env ? env : "";
  for (std::size_t at = 0; at < list.size();) {
    const std::size_t end = std::min(list.find(',', at), list.size());
    const std::string item = list.substr(at, end - at);
    const std::size_t colon = item.find(':');
    PeersRefinement r;
    r.block = std::atoi(item.substr(0, colon).c_str());
    if (colon != std::string::npos) r.tolerance_levels = std::atof(item.substr(colon + 1).c_str());
    if (r.block == 2 || r.block == 4) out.push_back(r);
    at = end + 1;
  }
  if (out.empty()) out = {{4, RenderSettings().refine_tolerance_levels}, {4, 12.0}};
  return out;
}

namespace fs = std::filesystem;
using json = nlohmann::json;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fmt(double v, int prec = 1) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(prec) << v;
  return o.str();
}

std::string cell(const std::string& s, int w) {
  std::string r = s;
  while (int(r.size()) < w) r = " " + r;
  return r;
}

std::string dims_text(const glm::ivec3& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

// --- Our frames -------------------------------------------------------------------------------

// A view of one scene as an application keeps it: settings and a FrameCache across frames.
struct OurView {
  Scene scene;
  Camera camera;
  RenderSettings settings;
  FrameCache cache;
  Image image;
  RenderStats last;
  // The last frame's process CPU time (all threads), as `rvx render --stats` frame_cpu_ms: what
  // the frame cost whatever else the machine ran meanwhile (the wall time waits for that too).
  double last_cpu_ms = 0.0;
  OurView(Scene s, Camera c, RenderSettings rs) : scene(std::move(s)), camera(c), settings(rs) { settings.cache = &cache; }
  double frame() {
    const std::clock_t cpu_start = std::clock();
    auto st = render(scene, camera, settings, image);
    last_cpu_ms = 1000.0 * double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    if (!st) return -1.0;
    last = *st;
    return st->render_ms;
  }
};

// Our 1/16-voxel reference of a view: the same scene, camera and shading, no early termination.
Image reference_image(const OurView& v) {
  RenderSettings rs = v.settings;
  rs.cache = nullptr;
  rs.refine_px = 0;  // every ray cast
  rs.step_mm = v.scene.volume->geometry.min_spacing_mm() / 16.0;
  rs.ert_threshold = 1.0;
  Image ref;
  (void)render(v.scene, v.camera, rs, ref);
  return ref;
}

// The scene's own copy of the voxels in memory advised for huge pages, as a reader leaves a
// volume it reads (scene/huge_pages.h): a plain copy would be in 4 KB pages and its frames would
// wait on more TLB misses than a user's do.
Scene volume_scene(const Volume& volume, const TransferFunction& table) {
  Scene s;
  s.volume = volume;
  std::visit(
      [](auto& voxels) {
        auto advised = advised_vector<typename std::decay_t<decltype(voxels)>::value_type>(voxels.size());
        std::copy(voxels.begin(), voxels.end(), advised.begin());
        voxels.swap(advised);
      },
      s.volume->voxels);
  s.transfer_function = table;
  return s;
}

TransferFunction preset(const std::string& name, const Volume& v) {
  const auto [lo, hi] = v.value_range();
  return *preset_transfer_function(name, lo, hi);
}

// Least-squares slope of log(y) against log(x): the exponent of y ~ x^e.
double fitted_exponent(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return 0.0;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += std::log(x[i]);
    my += std::log(y[i]);
  }
  mx /= double(n);
  my /= double(n);
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (std::log(x[i]) - mx) * (std::log(y[i]) - my);
    sxx += (std::log(x[i]) - mx) * (std::log(x[i]) - mx);
  }
  return sxx > 0 ? sxy / sxx : 0.0;
}

struct Bench {
  const PeersBenchOptions& opt;
  std::ostream& out;
  std::ostream& log;
  json J;
  int reps;
  int threads;  // both renderers
  std::string temp_dir;
  struct Target {
    std::string what;
    double value, limit;
    bool below;
    std::string unit;
  };
  std::vector<Target> targets;

  void target(const std::string& what, double value, double limit, bool below, const std::string& unit) {
    targets.push_back({what, value, limit, below, unit});
  }

  RenderSettings settings(double step_mm, bool shading) const {
    RenderSettings rs;
    rs.step_mm = step_mm;
    rs.shading = shading;
    rs.threads = opt.threads;
    return rs;
  }

  // --- 1. One-time work ------------------------------------------------------------------------
  void one_time_work(const std::vector<std::pair<std::string, const Volume*>>& volumes) {
    out << "\nOne-time work (medians of " << reps << "; load " << load_average() << ")\n";
    out << cell("volume", 26) << cell("voxels", 12) << cell("type", 8) << cell("bricks", 11) << cell("voxels/ns", 11)
        << cell("1-thread CPU", 14) << cell("voxels/CPU-ns", 15) << cell("occupancy", 11) << cell("table", 9) << "\n";
    tbb::task_arena one_thread(1);
    for (const auto& [name, v] : volumes) {
      std::vector<double> bricks, bricks_cpu, occupancy, lut_ms;
      const TransferFunction table = v->modality == "CT" ? preset("ct-bone", *v) : [&] {
        const auto [lo, hi] = v->value_range();
        return default_transfer_function(lo, hi, v->modality);
      }();
      for (int r = 0; r < reps; ++r) {
        auto t = Clock::now();
        const MinMaxBricks b = build_minmax_bricks(*v, nullptr);
        bricks.push_back(ms_since(t));
        // The same build on one thread, in CPU time: what it costs whatever the machine's load.
        one_thread.execute([&] {
          const double c0 = thread_cpu_ms();
          (void)build_minmax_bricks(*v, nullptr);
          bricks_cpu.push_back(thread_cpu_ms() - c0);
        });
        t = Clock::now();
        const ClassificationLut lut(table, 0.5);
        lut_ms.push_back(ms_since(t));
        t = Clock::now();
        const EmptySpaceMap m = classify_bricks(b, lut);
        occupancy.push_back(ms_since(t));
      }
      const double voxels = double(v->geometry.voxel_count());
      const double rate = voxels / (median(bricks) * 1e6), cpu_rate = voxels / (median(bricks_cpu) * 1e6);
      out << cell(name, 26) << cell(dims_text(v->geometry.dims), 12) << cell(v->datatype_name(), 8)
          << cell(fmt(median(bricks), 2) + " ms", 11) << cell(fmt(rate, 2), 11)
          << cell(fmt(median(bricks_cpu), 2) + " ms", 14) << cell(fmt(cpu_rate, 2), 15)
          << cell(fmt(median(occupancy), 2) + " ms", 11)
          << cell(fmt(median(lut_ms), 2) + " ms", 9) << "\n";
      J["one_time"].push_back({{"volume", name}, {"dims", {v->geometry.dims.x, v->geometry.dims.y, v->geometry.dims.z}},
                               {"type", v->datatype_name()}, {"bricks_ms", median(bricks)},
                               {"voxels_per_ns", rate}, {"bricks_cpu_1thread_ms", median(bricks_cpu)}, {"voxels_per_cpu_ns_1thread", cpu_rate}, {"occupancy_ms", median(occupancy)}, {"lut_ms", median(lut_ms)}});
      target("brick build, " + name + " (" + v->datatype_name() + ")", rate, 1.0, false, " voxels/ns");
    }
  }

  void faces_vs_embree() {
    const std::size_t faces = opt.quick ? 150000 : 1000000;
    std::string mesh_log;
    auto heads = cached_head_meshes(opt.data_dir + "/ch2.nii.gz", {}, {faces}, &mesh_log);
    log << mesh_log;
    if (!heads) {
      out << "\nprepare_faces vs Embree: head mesh unavailable (" << heads.error() << ")\n";
      return;
    }
    const std::vector<TriangleMesh> meshes = {(*heads)[0]};
    std::vector<double> ours, embree;
    // One ray: Embree's build is what is timed (embree_all_hits reports it apart from tracing).
    const std::vector<FloatRay> one_ray = {{glm::vec3(0.f, -500.f, 0.f), glm::vec3(0.f, 1.f, 0.f), 0.f}};
    for (int r = 0; r < reps; ++r) {
      const auto t = Clock::now();
      const PreparedFaces p = prepare_faces(meshes);
      ours.push_back(ms_since(t));
      if (embree_available()) embree.push_back(embree_all_hits(meshes, one_ray, opt.threads).build_ms);
    }
    out << "\nprepare_faces against Embree 3's BVH build, " << meshes[0].triangles.size()
        << " faces (interleaved, medians of " << reps << "; load " << load_average() << ")\n";
    out << "  prepare_faces " << fmt(median(ours), 1) << " ms";
    if (!embree.empty()) out << ", Embree BVH build " << fmt(median(embree), 1) << " ms";
    else out << "; Embree peer absent (" << kEmbreePeerModule << " is looked up beside this rvx), not judged";
    out << "\n";
    J["faces_vs_embree"] = {{"faces", meshes[0].triangles.size()}, {"prepare_faces_ms", median(ours)},
                            {"embree_build_ms", embree.empty() ? json(nullptr) : json(median(embree))}};
    if (!embree.empty())
      target("prepare_faces / Embree BVH build, " + std::to_string(meshes[0].triangles.size()) + " faces",
             median(ours) / median(embree), 1.0, true, "x");
  }

  // --- 2. First frame of rvx render ------------------------------------------------------------
  struct ColdRun {
    double first = 0, warm = 0, one_time = 0, load = 0;
  };
  Result<ColdRun> rvx_render(const std::string& args) {
    const std::string stats = temp_dir + "/cold.json", png = temp_dir + "/cold.png";
    std::error_code ec;
    const std::string exe = fs::read_symlink("/proc/self/exe", ec).string();
    const std::string cmd = "'" + exe + "' render " + args + " --repeat 6 --stats '" + stats + "' -o '" + png +
                            "' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) return Error{"rvx render " + args + " failed"};
    std::ifstream f(stats);
    const json j = json::parse(f, nullptr, false);
    if (j.is_discarded()) return Error{"rvx render wrote no stats"};
    return ColdRun{j["first_frame_ms"].get<double>(), j["warm_median_ms"].get<double>(), j["one_time_ms"].get<double>(),
                   j["load_ms"].get<double>()};
  }

  void first_frames(const Volume& ct140) {
    const std::string ct_path = temp_dir + "/ct140.nii";
    if (auto st = write_volume_file(ct_path, ct140); !st) {
      out << "\nFirst frames: cannot write the CT (" << st.error() << ")\n";
      return;
    }
    struct Case {
      std::string name, args;
    };
    const std::vector<Case> cases = {
        {"ch2bet 360x360", "--volume '" + opt.data_dir + "/ch2bet.nii.gz' --size 360x360 --step 0.5"},
        {"CT 512x512x140 bone 512x512", "--volume '" + ct_path + "' --tf ct-bone --size 512x512 --step 0.5"},
    };
    const int runs = opt.quick ? 3 : 5;
    std::map<std::string, std::vector<ColdRun>> got;
    for (int r = 0; r < runs; ++r)
      for (const auto& c : cases) {
        log << "rvx render --repeat 6, " << c.name << ", run " << r + 1 << " of " << runs << " ...\n" << std::flush;
        auto run = rvx_render(c.args);
        if (run) got[c.name].push_back(*run);
      }
    out << "\nFirst frame of `rvx render --repeat 6` (a fresh process each run, medians of " << runs << "; load "
        << load_average() << ")\n";
    out << cell("case", 30) << cell("first frame", 13) << cell("warm", 10) << cell("first/warm", 12)
        << cell("one-time", 10) << cell("share", 8) << "\n";
    for (const auto& c : cases) {
      const auto& v = got[c.name];
      if (v.empty()) {
        out << cell(c.name, 30) << "  (failed)\n";
        continue;
      }
      std::vector<double> first, warm, once, ratio, share;
      for (const auto& x : v) {
        first.push_back(x.first);
        warm.push_back(x.warm);
        once.push_back(x.one_time);
        ratio.push_back(x.first / x.warm);
        share.push_back(100.0 * x.one_time / x.first);
      }
      out << cell(c.name, 30) << cell(fmt(median(first), 1) + " ms", 13) << cell(fmt(median(warm), 1) + " ms", 10)
          << cell(fmt(median(ratio), 2), 12) << cell(fmt(median(once), 1) + " ms", 10) << cell(fmt(median(share), 1) + " %", 8)
          << "\n";
      J["first_frames"].push_back({{"case", c.name}, {"args", c.args}, {"first_frame_ms", median(first)},
                                   {"warm_median_ms", median(warm)}, {"first_over_warm", median(ratio)},
                                   {"one_time_ms", median(once)}, {"one_time_share_pct", median(share)}, {"runs", v.size()}});
      target("first frame / warm frame, " + c.name, median(ratio), 1.25, true, "x");
      if (c.name.rfind("ch2bet", 0) == 0) target("one-time share of the first frame, " + c.name, median(share), 25.0, true, " %");
    }
  }

  // --- 3. VTK side by side -------------------------------------------------------------------
  struct PeerCase {
    std::string name;
    const Volume* volume;
    TransferFunction table;
    int px;
    bool shading;
    double azimuth_deg = 0.0, elevation_deg = 0.0;
    bool ct = false;
  };

  std::map<std::string, double> our_warm_by_case;  // for the CT targets

  void peers(const std::vector<PeerCase>& cases) {
    std::vector<std::string> refined_not_judged;
    const std::vector<PeersRefinement> refinements = peers_refinements();
    out << "\nVTK " << "side by side: vtkFixedPointVolumeRayCastMapper (python3-vtk9, a subprocess) and ours, same "
           "table, step, view, viewport, " << threads << " threads; warm frames interleaved, medians of " << reps
        << "\n";
    auto peer = VtkPeer::start();
    if (!peer) {
      out << "  VTK peer skipped: " << peer.error() << "\n";
      J["vtk"] = {{"skipped", peer.error()}};
      // Our side of the CT cases still counts for the CT targets.
      for (const auto& c : cases) {
        if (!c.ct) continue;
        OurView ours(volume_scene(*c.volume, c.table), camera_of(c), settings(0.5, c.shading));
        ours.frame();
        std::vector<double> t;
        for (int r = 0; r < reps; ++r) t.push_back(ours.frame());
        our_warm_by_case[c.name] = median(t);
      }
      return;
    }
    out << "  VTK " << peer->version() << "; images aligned by mapping our camera into the volume's own frame "
           "(VTK's world: index x spacing, voxel rows read as stored); checked per case below "
           "(the identity beats every flip, quarter turn and shift by up to 2 px)\n";
    J["vtk"]["version"] = peer->version();
    out << cell("case", 34) << cell("ours", 9) << cell("ours CPU", 10) << cell("VTK", 9) << cell("VTK wall", 10) << cell("ours/VTK", 10)
        << cell("err ours", 10) << cell("err VTK", 9) << cell("max ours", 10) << cell("max VTK", 9) << cell("aligned", 9)
        << "\n";
    const Volume* loaded = nullptr;
    for (const auto& c : cases) {
      log << "VTK peer: " << c.name << " ...\n" << std::flush;
      if (loaded != c.volume) {
        if (auto st = peer->load(*c.volume); !st) {
          out << cell(c.name, 34) << "  VTK could not load the volume: " << st.error() << "\n";
          continue;
        }
        loaded = c.volume;
      }
      OurView ours(volume_scene(*c.volume, c.table), camera_of(c), settings(0.5, c.shading));
      const double our_first = ours.frame();
      const BoundingSphere bounds = scene_bounds(ours.scene, nullptr);
      const View view = make_view(ours.camera, bounds.center, bounds.radius_mm);
      VtkRenderSetup vs;
      vs.table = c.table;
      vs.step_mm = 0.5;
      vs.shading = c.shading;
      vs.threads = threads;
      vs.width = vs.height = c.px;
      vs.camera = vtk_camera_of(view, c.volume->geometry);
      if (auto st = peer->setup(vs); !st) {
        out << cell(c.name, 34) << "  VTK setup failed: " << st.error() << "\n";
        continue;
      }
      auto vtk_first = peer->render(1);
      if (!vtk_first) {
        out << cell(c.name, 34) << "  VTK failed: " << vtk_first.error() << "\n";
        continue;
      }
      // Ours with image-space refinement beside ours exact, interleaved with both.
      std::vector<std::unique_ptr<OurView>> refined;
      for (const PeersRefinement& rf : refinements) {
        RenderSettings rs = settings(0.5, c.shading);
        rs.refine_px = rf.block;
        rs.refine_tolerance_levels = rf.tolerance_levels;
        refined.push_back(std::make_unique<OurView>(volume_scene(*c.volume, c.table), camera_of(c), rs));
        refined.back()->frame();
      }
      std::vector<double> t_ours, t_ours_cpu, t_vtk, t_vtk_wall;
      std::vector<std::vector<double>> t_ref(refined.size()), t_ref_cpu(refined.size());
      for (int r = 0; r < reps; ++r) {
        t_ours.push_back(ours.frame());
        t_ours_cpu.push_back(ours.last_cpu_ms);
        for (std::size_t k = 0; k < refined.size(); ++k) {
          t_ref[k].push_back(refined[k]->frame());
          t_ref_cpu[k].push_back(refined[k]->last_cpu_ms);
        }
        auto f = peer->render(1);
        if (!f) break;
        t_vtk.push_back(f->mapper_ms[0]);
        t_vtk_wall.push_back(f->wall_ms[0]);
      }
      auto vtk_img = peer->image();
      if (!vtk_img || t_vtk.empty()) {
        out << cell(c.name, 34) << "  VTK image failed\n";
        continue;
      }
      const Image ref = reference_image(ours);
      const auto ref8 = ref.to_rgb8(), ours8 = ours.image.to_rgb8(), vtk8 = vtk_img->to_rgb8();
      const std::vector<std::uint8_t> bg = {0, 0, 0};
      const ErrorPct e_ours = error_pct(ours8, ref8, bg), e_vtk = error_pct(vtk8, ref8, bg);
      const Alignment al = check_alignment(vtk8, ours8, c.px, c.px);
      if (const char* dump = std::getenv("RVX_PEERS_DUMP"); dump && *dump) {
        // The three images of the case, to look at: RVX_PEERS_DUMP=DIR.
        std::string stem = c.name;
        std::replace(stem.begin(), stem.end(), ' ', '_');
        for (const auto& [what, px] : {std::pair{"ours", &ours8}, std::pair{"vtk", &vtk8}, std::pair{"reference", &ref8}})
          (void)write_png(std::string(dump) + "/" + stem + "_" + what + ".png", Rgb8Image{c.px, c.px, *px});
      }
      const double mo = median(t_ours), mv = median(t_vtk), mw = median(t_vtk_wall);
      our_warm_by_case[c.name] = mo;
      out << cell(c.name, 34) << cell(fmt(mo, 1), 9) << cell(fmt(median(t_ours_cpu), 1), 10) << cell(fmt(mv, 1), 9) << cell(fmt(mw, 1), 10)
          << cell(fmt(mo / mv, 2), 10) << cell(fmt(e_ours.rmse, 2) + "%", 10) << cell(fmt(e_vtk.rmse, 2) + "%", 9)
          << cell(fmt(e_ours.max, 1) + "%", 10) << cell(fmt(e_vtk.max, 1) + "%", 9)
          << cell(al.agrees() ? "yes" : al.best + " " + std::to_string(al.dx) + "," + std::to_string(al.dy), 9) << "\n";
      J["vtk"]["cases"].push_back({{"case", c.name},
                                   {"viewport", c.px},
                                   {"shading", c.shading},
                                   {"step_mm", 0.5},
                                   {"ours_ms", mo},
                                   {"ours_first_ms", our_first},
                                   {"ours_cpu_ms", median(t_ours_cpu)},
                                   {"load", load_average()},
                                   {"vtk_mapper_ms", mv},
                                   {"vtk_wall_ms", mw},
                                   {"vtk_first_wall_ms", vtk_first->wall_ms[0]},
                                   {"ratio", mo / mv},
                                   {"rmse_ours_pct", e_ours.rmse},
                                   {"rmse_vtk_pct", e_vtk.rmse},
                                   {"max_ours_pct", e_ours.max},
                                   {"max_vtk_pct", e_vtk.max},
                                   {"alignment", {{"best", al.best}, {"dx", al.dx}, {"dy", al.dy},
                                                  {"rmse_identity_pct", al.rmse_identity},
                                                  {"rmse_next_best_pct", al.rmse_next}}},
                                   {"samples", ours.last.samples},
                                   {"repetitions", t_ours.size()}});
      target("ours / VTK warm frame, " + c.name, mo / mv, 1.0 / 3.0, true, "x");
      target("our error / VTK's against the 1/16-voxel reference, " + c.name, e_ours.rmse / std::max(e_vtk.rmse, 1e-9),
             1.0, true, "x");
      for (std::size_t k = 0; k < refined.size(); ++k) {
        const OurView& rv = *refined[k];
        const ErrorPct e_refined = error_pct(rv.image.to_rgb8(), ref8, bg);
        const double mr = median(t_ref[k]);
        const std::string what = "refine " + std::to_string(refinements[k].block) + " tol " +
                                 fmt(refinements[k].tolerance_levels, 0);
        const double interpolated = 100.0 * double(rv.last.rays_interpolated) /
                                    double(std::max<std::uint64_t>(1, rv.last.rays_interpolated + rv.last.rays));
        out << cell("  + " + what, 34) << cell(fmt(mr, 1), 9) << cell(fmt(median(t_ref_cpu[k]), 1), 10) << cell("", 9)
            << cell("", 10) << cell(fmt(mr / mv, 2), 10) << cell(fmt(e_refined.rmse, 2) + "%", 10) << cell("", 9)
            << cell(fmt(e_refined.max, 1) + "%", 10) << cell("", 9) << cell("", 9) << "   " << fmt(interpolated, 0)
            << " % of pixels interpolated\n";
        J["vtk"]["cases"].back()["refined"].push_back({{"refine_px", refinements[k].block},
                                                       {"refine_tolerance_levels", refinements[k].tolerance_levels},
                                                       {"ours_ms", mr},
                                                       {"ours_cpu_ms", median(t_ref_cpu[k])},
                                                       {"ratio", mr / mv},
                                                       {"rmse_pct", e_refined.rmse},
                                                       {"max_pct", e_refined.max},
                                                       {"rays", rv.last.rays},
                                                       {"rays_interpolated", rv.last.rays_interpolated}});
        // A refined frame counts for the speed target only at no larger error than VTK's.
        if (e_refined.rmse <= e_vtk.rmse)
          target("ours " + what + " / VTK warm frame (its error " + fmt(e_refined.rmse, 2) + " % <= VTK's " +
                     fmt(e_vtk.rmse, 2) + " %), " + c.name,
                 mr / mv, 1.0 / 3.0, true, "x");
        else
          refined_not_judged.push_back(c.name + " " + what + " (error " + fmt(e_refined.rmse, 2) + " % > VTK's " +
                                       fmt(e_vtk.rmse, 2) + " %)");
      }
    }
    if (!refined_not_judged.empty()) {
      out << "  refined rows not judged against the speed target (their error exceeds VTK's):";
      for (const auto& n : refined_not_judged) out << " " << n << ";";
      out << "\n";
    }
    out << "  (+ refine B tol L: ours with image-space refinement, --refine B --refine-tolerance L, timed "
           "interleaved with the rows above; rays cast only where a block's corners differ; judged against the "
           "speed target only where its error is no larger than VTK's; RVX_PEERS_REFINE=B:L,... chooses them)\n";
    out << "  (ms: warm frame medians; ours CPU = our frame's process CPU time, all threads (on a loaded machine the wall time also waits for others' work); VTK = the mapper's own time, VTK wall = the window's Render(), which adds "
           "showing the image through Xvfb's software OpenGL; err: RMSE of 8-bit RGB against our reference at 1/16 "
           "voxel without early termination, over pixels either image covers, % of full scale; max: largest channel "
           "error)\n";
  }

  static Camera camera_of(const PeerCase& c) {
    Camera cam;
    cam.width = cam.height = c.px;
    cam.azimuth_deg = c.azimuth_deg;
    cam.elevation_deg = c.elevation_deg;
    return cam;
  }

  // --- 4. Cost growth -----------------------------------------------------------------------
  void cost_growth(const Volume& ct300, const TransferFunction& bone) {
    out << "\nCost growth: warm frame of the CT phantom, bone table, no shading (medians of " << reps << "; load "
        << load_average() << ")\n";
    auto series = [&](const std::string& what, const std::string& x_name, auto make) {
      std::vector<double> x, t, rays, samples;
      out << "  " << what << "\n";
      out << cell(x_name, 18) << cell("frame", 10) << cell("rays", 11) << cell("samples", 13) << cell("ns/sample", 11) << "\n";
      json rows = json::array();
      for (int i = 0;; ++i) {
        std::unique_ptr<OurView> v;
        double xv = 0.0;
        std::string label;
        if (!make(i, v, xv, label)) break;
        v->frame();
        std::vector<double> ms;
        for (int r = 0; r < reps; ++r) ms.push_back(v->frame());
        const double m = median(ms);
        x.push_back(xv);
        t.push_back(m);
        rays.push_back(double(v->last.rays));
        samples.push_back(double(v->last.samples));
        const double ns = 1e6 * m * double(v->last.threads) / std::max(1.0, double(v->last.samples));
        out << cell(label, 18) << cell(fmt(m, 1) + " ms", 10) << cell(std::to_string(v->last.rays), 11)
            << cell(std::to_string(v->last.samples), 13) << cell(fmt(ns, 1), 11) << "\n";
        rows.push_back({{"x", xv}, {"label", label}, {"ms", m}, {"rays", v->last.rays}, {"samples", v->last.samples}});
      }
      const double e = fitted_exponent(x, t);
      out << "  fitted exponent: frame time ~ " << x_name << "^" << fmt(e, 2) << "  (samples ~ " << x_name << "^"
          << fmt(fitted_exponent(x, samples), 2) << ")\n";
      J["cost_growth"].push_back({{"series", what}, {"x", x_name}, {"exponent", e},
                                  {"samples_exponent", fitted_exponent(x, samples)}, {"rows", rows}});
    };
    const std::vector<int> viewports = {256, 512, 720, 1024, 1440};
    series("viewport (CT 512x512x300, step 0.5 mm)", "rays", [&](int i, std::unique_ptr<OurView>& v, double& x, std::string& label) {
      if (i >= int(viewports.size())) return false;
      Camera cam;
      cam.width = cam.height = viewports[std::size_t(i)];
      v = std::make_unique<OurView>(volume_scene(ct300, bone), cam, settings(0.5, false));
      v->frame();
      x = double(v->last.rays);
      label = std::to_string(cam.width) + "^2";
      return true;
    });
    std::vector<std::pair<glm::ivec3, glm::dvec3>> sizes = {{{128, 128, 128}, {1.8, 1.8, 1.4}},
                                                            {{256, 256, 150}, {0.9, 0.9, 1.2}},
                                                            {{384, 384, 225}, {0.6, 0.6, 0.8}},
                                                            {{512, 512, 300}, {0.45, 0.45, 0.6}}};
    if (!opt.quick) sizes.push_back({{512, 512, 600}, {0.45, 0.45, 0.3}});
    std::unique_ptr<Volume> sized;
    series("volume size (the phantom generated at each size over the same 230 x 230 x 180 mm, 512x512, step 0.5 mm)",
           "voxels", [&](int i, std::unique_ptr<OurView>& v, double& x, std::string& label) {
             if (i >= int(sizes.size())) return false;
             ClinicalCtOptions po;
             po.dims = sizes[std::size_t(i)].first;
             po.spacing_mm = sizes[std::size_t(i)].second;
             log << "phantom " << dims_text(po.dims) << " ...\n" << std::flush;
             sized = std::make_unique<Volume>(po.dims == ct300.geometry.dims && po.spacing_mm == ct300.geometry.spacing_mm
                                                  ? ct300
                                                  : make_clinical_head_ct(po));
             Camera cam;
             cam.width = cam.height = 512;
             v = std::make_unique<OurView>(volume_scene(*sized, bone), cam, settings(0.5, false));
             x = double(sized->geometry.voxel_count());
             label = dims_text(po.dims);
             return true;
           });
    sized.reset();
    const std::vector<double> steps = {2.0, 1.0, 0.5, 0.25, 0.125};
    series("step (CT 512x512x300, 512x512)", "samples", [&](int i, std::unique_ptr<OurView>& v, double& x, std::string& label) {
      if (i >= int(steps.size())) return false;
      Camera cam;
      cam.width = cam.height = 512;
      v = std::make_unique<OurView>(volume_scene(ct300, bone), cam, settings(steps[std::size_t(i)], false));
      v->frame();
      x = double(v->last.samples);
      label = fmt(steps[std::size_t(i)], 3) + " mm";
      return true;
    });
  }
};

}  // namespace

bool PeersBenchOptions::runs(const std::string& section) const {
  return only.empty() || std::find(only.begin(), only.end(), section) != only.end();
}

Result<std::string> run_peers_bench(const PeersBenchOptions& opt, std::ostream& out, std::ostream& log) {
  const auto bench_start = Clock::now();
  Bench b{opt, out, log, json::object(), opt.quick ? 5 : 9,
          opt.threads > 0 ? opt.threads : int(std::thread::hardware_concurrency()), {}, {}, {}};
  b.J["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()}, {"load_at_start", load_average()}};
  b.J["quick"] = opt.quick;
  std::error_code ec;
  b.temp_dir = (fs::temp_directory_path() / ("rvx_peers_" + std::to_string(getpid()))).string();
  fs::create_directories(b.temp_dir, ec);
  struct Cleanup {
    std::string dir;
    ~Cleanup() {
      std::error_code e;
      fs::remove_all(dir, e);
    }
  } cleanup{b.temp_dir};

  // --- Data ------------------------------------------------------------------------------------
  auto ch2bet = read_volume_file(opt.data_dir + "/ch2bet.nii.gz");
  if (!ch2bet) return Error{ch2bet.error()};
  auto ch2 = read_volume_file(opt.data_dir + "/ch2.nii.gz");
  if (!ch2) return Error{ch2.error()};
  log << "generating the CT phantoms ...\n" << std::flush;
  auto t0 = Clock::now();
  ClinicalCtOptions p140;
  p140.dims = {512, 512, 140};
  p140.spacing_mm = {0.45, 0.45, 1.0};
  const Volume ct140 = make_clinical_head_ct(p140);
  const Volume ct300 = make_clinical_head_ct(ClinicalCtOptions{});
  std::unique_ptr<Volume> ct600;
  if (!opt.quick && opt.runs("one-time")) {
    ClinicalCtOptions p600;
    p600.dims = {512, 512, 600};
    p600.spacing_mm = {0.45, 0.45, 0.3};
    ct600 = std::make_unique<Volume>(make_clinical_head_ct(p600));
  }
  out << "Data: ch2bet " << dims_text(ch2bet->geometry.dims) << " " << ch2bet->datatype_name() << ", ch2 "
      << dims_text(ch2->geometry.dims) << ", CT phantoms (int16 HU) 512x512x140 (0.45 x 0.45 x 1 mm) and 512x512x300 "
         "(0.45 x 0.45 x 0.6 mm)"
      << (ct600 ? " and 512x512x600 (0.3 mm slices)" : "") << ", generated in " << fmt(ms_since(t0) / 1000.0, 1)
      << " s; " << b.threads << " threads; load " << load_average() << "\n";

  // --- 1. One-time work -------------------------------------------------------------------------
  std::vector<std::pair<std::string, const Volume*>> volumes = {
      {"ch2 (whole head)", &*ch2}, {"ch2bet", &*ch2bet}, {"CT 512x512x140", &ct140}, {"CT 512x512x300", &ct300}};
  if (ct600) volumes.push_back({"CT 512x512x600", ct600.get()});
  if (opt.runs("one-time")) {
    b.one_time_work(volumes);
    b.faces_vs_embree();
  }
  ct600.reset();

  // --- 2. First frames ---------------------------------------------------------------------------
  if (opt.runs("first-frames")) b.first_frames(ct140);

  // --- 3. VTK side by side -------------------------------------------------------------------------
  const auto [blo, bhi] = ch2bet->value_range();
  const TransferFunction brain_table = default_transfer_function(blo, bhi, ch2bet->modality);
  const TransferFunction skin = preset("mr-skin", *ch2);
  const TransferFunction bone = preset("ct-bone", ct300), soft = preset("ct-soft-tissue", ct300);
  using PC = Bench::PeerCase;
  std::vector<PC> cases = {
      {"ch2bet 360x360", &*ch2bet, brain_table, 360, false},
      {"ch2bet 720x720", &*ch2bet, brain_table, 720, false},
      {"ch2 skin 720x720", &*ch2, skin, 720, false, 30.0, 10.0},
      {"CT300 bone 512x512", &ct300, bone, 512, false, 30.0, 10.0, true},
      {"CT300 bone shaded 720x720", &ct300, bone, 720, true, 30.0, 10.0, true},
      {"CT300 soft tissue 720x720", &ct300, soft, 720, false, 30.0, 10.0, true},
  };
  if (!opt.quick) {
    cases.push_back({"CT300 bone 720x720", &ct300, bone, 720, false, 30.0, 10.0, true});
    cases.push_back({"CT300 soft tissue shaded 720x720", &ct300, soft, 720, true, 30.0, 10.0, true});
    cases.push_back({"ch2bet shaded 360x360", &*ch2bet, brain_table, 360, true});
  }
  if (opt.runs("vtk")) b.peers(cases);
  if (b.our_warm_by_case.count("CT300 bone shaded 720x720"))
    b.target("CT 512x512x300, bone + shading, 720x720 warm frame", b.our_warm_by_case["CT300 bone shaded 720x720"], 100.0,
             true, " ms");
  if (b.our_warm_by_case.count("CT300 bone 512x512"))
    b.target("CT 512x512x300, bone, no shading, 512x512 warm frame", b.our_warm_by_case["CT300 bone 512x512"], 40.0, true,
             " ms");

  // --- 4. Cost growth -------------------------------------------------------------------------------
  if (opt.runs("growth")) b.cost_growth(ct300, bone);

  // --- Targets ------------------------------------------------------------------------------------
  out << "\nTargets (load " << load_average() << ")\n";
  for (const auto& t : b.targets) {
    const bool ok = t.below ? t.value <= t.limit : t.value >= t.limit;
    out << "  [" << (ok ? "met" : "MISSED") << "] " << t.what << ": " << fmt(t.value, 2) << t.unit << " ("
        << (t.below ? "<= " : ">= ") << fmt(t.limit, 2) << t.unit << ")\n";
    b.J["targets"].push_back({{"what", t.what}, {"value", t.value}, {"limit", t.limit}, {"met", ok}});
  }
  const double s = ms_since(bench_start) / 1000.0;
  out << "\nbench finished in " << fmt(s, 1) << " s\n";
  b.J["bench_seconds"] = s;
  return b.J.dump(2);
}

}  // namespace rvx
