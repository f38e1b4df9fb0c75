#include "bench/speed_accuracy.h"

#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "bench/vtk_peer.h"
#include "render/caster.h"
#include "render/frame_cache_parts.h"
#include "render/tiles.h"
#include "render/timing.h"
#include "render/volume/label_classifier.h"

namespace rvx {
namespace {

std::string step_text(double v) {
  if (v >= 1.0) {
    std::ostringstream o;
    o << v;
    return o.str();
  }
  return "1/" + std::to_string(int(std::lround(1.0 / v)));
}

std::string ert_text(double t) {
  if (t >= 1.0) return "1.0";
  std::ostringstream o;
  o << t;
  std::string s = o.str();
  return s.substr(s.find('.'));
}

// The configuration RenderSettings' defaults give on a scene whose table is `tf` (the step:
// default_step_voxels, half the smallest voxel or a quarter for a narrow band).
SpeedAccuracyConfig default_config(double step_voxels) {
  const RenderSettings d;
  SpeedAccuracyConfig c;
  c.step_voxels = step_voxels;
  c.opacity_correction = d.opacity_correction;
  c.ess = d.empty_space_skipping;
  c.ert = d.ert_threshold;
  c.classify = d.classify;
  c.jitter = d.jitter;
  return c;
}

bool same_config(const SpeedAccuracyConfig& a, const SpeedAccuracyConfig& b) {
  return a.step_voxels == b.step_voxels && a.opacity_correction == b.opacity_correction && a.ess == b.ess &&
         a.ert == b.ert && a.classify == b.classify && a.jitter == b.jitter;
}

double max_change(const Image& a, const Image& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(double(a.pixels[i][c]) - double(b.pixels[i][c])));
  return worst;
}

bool identical(const Image& a, const Image& b) {
  return a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)) == 0;
}

const SpeedAccuracyRow* find_row(const std::vector<SpeedAccuracyRow>& rows, const std::string& scene,
                                 const SpeedAccuracyConfig& c) {
  for (const auto& r : rows)
    if (r.scene == scene && r.peer.empty() && same_config(r.config, c)) return &r;
  return nullptr;
}

std::vector<std::string> scenes_of(const std::vector<SpeedAccuracyRow>& rows) {
  std::vector<std::string> s;
  for (const auto& r : rows)
    if (std::find(s.begin(), s.end(), r.scene) == s.end()) s.push_back(r.scene);
  return s;
}

}  // namespace

ImageErrorPct speed_accuracy_error(const Image& img, const Image& ref) {
  const int w = ref.width, h = ref.height;
  // The error image, zero where neither image covers the pixel (both show the background).
  std::vector<glm::dvec3> d(ref.pixels.size(), glm::dvec3(0.0));
  std::vector<std::uint8_t> covered(ref.pixels.size(), 0);
  double sum = 0.0, worst = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ref.pixels.size(); ++i) {
    const glm::vec4 &a = img.pixels[i], &b = ref.pixels[i];
    if (!(a.a > 0.f || b.a > 0.f)) continue;
    covered[i] = 1;
    for (int c = 0; c < 3; ++c) {
      d[i][c] = double(a[c]) - double(b[c]);
      sum += d[i][c] * d[i][c];
      worst = std::max(worst, std::abs(d[i][c]));
    }
    n += 3;
  }
  // Rings: the error's lag-1 autocovariance once its 9 x 9 local mean (the smooth bias) is taken
  // out, over covered pixel pairs. A ring pattern of period P pixels gives cos(2 pi / P) of its
  // power (> 0 for P > 4); pixel-to-pixel noise gives 0 or, for the jitter's interleaved
  // gradient noise, less.
  constexpr int r = 4;
  std::vector<glm::dvec3> sat((std::size_t(w) + 1) * (std::size_t(h) + 1), glm::dvec3(0.0));
  auto S = [&](int x, int y) -> glm::dvec3& { return sat[std::size_t(y) * std::size_t(w + 1) + std::size_t(x)]; };
  for (int y = 0; y < h; ++y) {
    glm::dvec3 row(0.0);
    for (int x = 0; x < w; ++x) {
      row += d[std::size_t(y) * std::size_t(w) + std::size_t(x)];
      S(x + 1, y + 1) = S(x + 1, y) + row;
    }
  }
  std::vector<glm::dvec3> e(d.size(), glm::dvec3(0.0));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int x0 = std::max(0, x - r), x1 = std::min(w, x + r + 1), y0 = std::max(0, y - r), y1 = std::min(h, y + r + 1);
      const glm::dvec3 mean = (S(x1, y1) - S(x0, y1) - S(x1, y0) + S(x0, y0)) / double((x1 - x0) * (y1 - y0));
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      e[i] = d[i] - mean;
    }
  double cov = 0.0;
  std::size_t pairs = 0;
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      if (!covered[i] || !covered[i + 1] || !covered[i + std::size_t(w)]) continue;
      cov += 0.5 * (glm::dot(e[i], e[i + 1]) + glm::dot(e[i], e[i + std::size_t(w)])) / 3.0;
      ++pairs;
    }
  ImageErrorPct q;
  if (n) q.rmse = 100.0 * std::sqrt(sum / double(n));
  if (pairs) {
    const double c = cov / double(pairs);
    q.ring = 100.0 * std::copysign(std::sqrt(std::abs(c)), c);
  }
  q.max_abs = 100.0 * worst;
  return q;
}

std::string SpeedAccuracyConfig::label() const {
  return step_text(step_voxels) + "v " + (opacity_correction ? "oc" : "no-oc") + (ess ? " ess " : " ") +
         ert_text(ert) + (classify == SegmentClassification::preintegrated ? " pre"
                          : classify == SegmentClassification::adaptive    ? " adapt"
                          : classify == SegmentClassification::automatic   ? " auto"
                                                                            : "") +
         (jitter ? " jit" : "") +
         (refine_px > 0 ? " r" + std::to_string(refine_px) + "t" + step_text(refine_tolerance_levels) : "");
}

namespace {
// The default classification and jitter with ESS and ERT 0.99, refined in blocks of each size.
void append_refined(std::vector<SpeedAccuracyConfig>& out, std::initializer_list<double> steps,
                    std::initializer_list<int> blocks, double tolerance = RenderSettings().refine_tolerance_levels) {
  for (const double step : steps)
    for (const int block : blocks) {
      SpeedAccuracyConfig c{step, true, true, 0.99};
      c.refine_px = block;
      c.refine_tolerance_levels = tolerance;
      out.push_back(c);
    }
}
}  // namespace

std::vector<SpeedAccuracyConfig> speed_accuracy_configs() {
  std::vector<SpeedAccuracyConfig> out;
  for (double step : {4.0, 2.0, 1.0, 0.5, 0.25})
    for (bool oc : {true, false})
      for (double ert : {1.0, 0.99, 0.9})  // 1.0 first: the others are compared with it
        for (bool ess : {false, true})     // off first: on must reproduce it bitwise
          out.push_back({step, oc, ess, ert});
  for (const auto classify : {SegmentClassification::point, SegmentClassification::preintegrated})
    for (const bool jitter : {false, true}) {
      if (classify == RenderSettings().classify && jitter == RenderSettings().jitter) continue;  // above
      for (double step : {4.0, 2.0, 1.0, 0.5, 0.25}) out.push_back({step, true, true, 0.99, classify, jitter});
    }
  for (double step : {4.0, 2.0, 1.0, 0.5, 0.25})
    out.push_back({step, true, true, 0.99, SegmentClassification::adaptive, RenderSettings().jitter});
  append_refined(out, {1.0, 0.5, 0.25}, {2, 4});
  for (const double tol : {2.0, 6.0}) append_refined(out, {1.0, 0.5}, {4}, tol);
  return out;
}

std::vector<SpeedAccuracyConfig> speed_accuracy_quick_configs() {
  std::vector<SpeedAccuracyConfig> out;
  const bool jit = RenderSettings().jitter;
  for (double step : {1.0, 0.5, 0.25}) {
    out.push_back({step, true, false, 1.0});  // the ESS-off image the next one must reproduce
    out.push_back({step, true, true, 0.99});
    out.push_back({step, true, true, 0.99, SegmentClassification::point, !jit});
    out.push_back({step, true, true, 0.99, SegmentClassification::preintegrated, jit});
    out.push_back({step, true, false, 0.99, SegmentClassification::adaptive, jit});
    out.push_back({step, true, true, 0.99, SegmentClassification::adaptive, jit});
  }
  append_refined(out, {1.0, 0.5}, {4});
  return out;
}

Result<std::vector<SpeedAccuracyRow>> measure_speed_accuracy(const std::string& name, const Scene& scene,
                                                             const SpeedAccuracyOptions& options) {
  if (!scene.volume) return Error{name + ": the speed-accuracy study needs a volume"};
  const double voxel = scene.volume->geometry.min_spacing_mm();
  RenderSettings base;
  base.threads = options.threads;
  Image reference;
  {
    RenderSettings s = base;
    s.step_mm = options.reference_step_voxels * voxel;
    s.classify = SegmentClassification::point;  // the same reference whatever the default
    s.ert_threshold = 1.0;
    s.empty_space_skipping = false;
    auto st = render(scene, options.camera, s, reference);
    if (!st) return Error{name + ": reference: " + st.error()};
    if (options.image) options.image(name, "reference", reference);
  }
  // The bricks are built once per volume, as an interactive session keeps them; their cost is
  // reported apart (ess_build_ms).
  FrameCache cache;
  double ess_build_ms = 0.0;
  {
    const auto t0 = Clock::now();
    const ClassificationLut lut(scene.transfer_function, 0.5 * voxel);
    LabelClassification labels;
    if (scene.labels) labels = make_label_classification(scene.labels->table, lut, 0.5 * voxel);
    cache.parts().empty_space.get(*scene.volume, scene.labels ? &*scene.labels : nullptr, lut, scene.labels ? &labels : nullptr);
    ess_build_ms = ms_since(t0);
  }
  std::vector<SpeedAccuracyRow> rows;
  // Images kept for the within-study checks, keyed by (step, oc, ess, ert).
  using Key = std::tuple<double, bool, double, SegmentClassification, bool, int, double>;  // all but ESS
  std::map<Key, Image> kept;
  auto key = [](const SpeedAccuracyConfig& c, double ert) {
    return Key{c.step_voxels, c.opacity_correction, ert, c.classify, c.jitter, c.refine_px, c.refine_tolerance_levels};
  };
  for (const auto& cfg : options.configs) {
    RenderSettings s = base;
    s.step_mm = cfg.step_voxels * voxel;
    s.opacity_correction = cfg.opacity_correction;
    s.empty_space_skipping = cfg.ess;
    s.ert_threshold = cfg.ert;
    s.classify = cfg.classify;
    s.jitter = cfg.jitter;
    s.refine_px = cfg.refine_px;
    s.refine_tolerance_levels = cfg.refine_tolerance_levels;
    s.cache = &cache;
    std::vector<double> wall, cpu;
    Image img;
    RenderStats last;
    for (int r = 0; r < std::max(1, options.repeats); ++r) {
      const std::clock_t c0 = std::clock();
      auto st = render(scene, options.camera, s, img);
      const std::clock_t c1 = std::clock();
      if (!st) return Error{name + ": " + cfg.label() + ": " + st.error()};
      wall.push_back(st->render_ms);
      cpu.push_back(1000.0 * double(c1 - c0) / CLOCKS_PER_SEC);
      last = *st;
    }
    std::sort(wall.begin(), wall.end());
    std::sort(cpu.begin(), cpu.end());
    const std::vector<double>& times = options.cpu_time ? cpu : wall;
    SpeedAccuracyRow row;
    row.scene = name;
    row.default_step_voxels = default_step_voxels(scene.transfer_function, effective_classification(scene, base));
    row.config = cfg;
    row.step_mm = s.step_mm;
    row.median_ms = times[times.size() / 2];
    row.ess_build_ms = ess_build_ms;
    row.min_ms = times.front();
    row.median_wall_ms = wall[wall.size() / 2];
    row.median_cpu_ms = cpu[cpu.size() / 2];
    const ImageErrorPct e = speed_accuracy_error(img, reference);
    row.rmse_pct = e.rmse;
    row.max_abs_pct = e.max_abs;
    row.ring_pct = e.ring;
    row.samples = last.samples;
    row.samples_skipped = last.samples_skipped;
    row.rays_terminated_early = last.rays_terminated_early;
    auto full = kept.find(key(cfg, 1.0));
    if (full != kept.end()) row.ert_change_pct = 100.0 * max_change(img, full->second);
    if (cfg.ess) {
      auto off = kept.find(key(cfg, cfg.ert));
      if (off != kept.end()) row.same_as_without_ess = identical(img, off->second);
    }
    if (!cfg.ess) kept[key(cfg, cfg.ert)] = img;
    if (options.image) options.image(name, cfg.label(), img);
    if (options.progress) {
      std::ostringstream o;
      o << name << " " << cfg.label() << ": " << row.median_ms << " ms, RMSE " << row.rmse_pct << " %, max "
        << row.max_abs_pct << " %";
      options.progress(o.str());
    }
    rows.push_back(row);
  }
  if (options.vtk && scene.meshes.empty()) {
    // VTK on the same volume, table, view and threads; its 8-bit RGB against our reference, over
    // the pixels either covers (VTK's background is black, as ours).
    VtkPeer& peer = *options.vtk;
    if (auto st = peer.load(*scene.volume); !st) return Error{name + ": VTK: " + st.error()};
    const BoundingSphere bounds = scene_bounds(scene, nullptr);
    const View view = make_view(options.camera, bounds.center, bounds.radius_mm);
    for (double step : options.vtk_steps_voxels) {
      VtkRenderSetup vs;
      vs.table = scene.transfer_function;
      vs.step_mm = step * voxel;
      vs.threads = options.threads;
      vs.width = options.camera.width;
      vs.height = options.camera.height;
      vs.camera = vtk_camera_of(view, scene.volume->geometry);
      if (auto st = peer.setup(vs); !st) return Error{name + ": VTK setup: " + st.error()};
      if (auto first = peer.render(1); !first) return Error{name + ": VTK: " + first.error()};  // warm-up
      auto f = peer.render(std::max(1, options.repeats));
      if (!f) return Error{name + ": VTK: " + f.error()};
      auto img = peer.image();
      if (!img) return Error{name + ": VTK image: " + img.error()};
      for (auto& px : img->pixels) px.a = (px.r > 0.f || px.g > 0.f || px.b > 0.f) ? 1.f : 0.f;
      std::vector<double> t = f->mapper_ms, w = f->wall_ms;
      std::sort(t.begin(), t.end());
      std::sort(w.begin(), w.end());
      SpeedAccuracyRow row;
      row.scene = name;
      row.default_step_voxels = default_step_voxels(scene.transfer_function, effective_classification(scene, base));
      row.peer = "VTK " + peer.version();
      row.config.step_voxels = step;
      row.step_mm = vs.step_mm;
      row.median_ms = t[t.size() / 2];
      row.min_ms = t.front();
      row.median_wall_ms = w[w.size() / 2];
      row.median_cpu_ms = 0.0;  // not measured: another process
      const ImageErrorPct e = speed_accuracy_error(*img, reference);
      row.rmse_pct = e.rmse;
      row.max_abs_pct = e.max_abs;
      row.ring_pct = e.ring;
      if (options.progress) {
        std::ostringstream o;
        o << name << " " << row.peer << " " << step_text(step) << "v: " << row.median_ms << " ms, RMSE "
          << row.rmse_pct << " %, max " << row.max_abs_pct << " %";
        options.progress(o.str());
      }
      if (options.image) options.image(name, "VTK " + step_text(step) + "v", *img);
      rows.push_back(row);
    }
  }
  return rows;
}

std::string speed_accuracy_csv(const std::vector<SpeedAccuracyRow>& rows) {
  std::ostringstream o;
  o << "scene,config,step_voxels,step_mm,opacity_correction,ess,ert,median_ms,min_ms,rmse_pct,max_abs_pct,"
       "samples,samples_skipped,rays_terminated_early,ert_change_pct,same_as_without_ess,ess_build_ms,"
       "median_wall_ms,median_cpu_ms,classify,jitter,peer,ring_pct\n";
  for (const auto& r : rows)
    o << r.scene << "," << (r.peer.empty() ? r.config.label() : r.peer + " " + step_text(r.config.step_voxels) + "v") << "," << r.config.step_voxels << "," << r.step_mm << ","
      << r.config.opacity_correction << "," << r.config.ess << "," << r.config.ert << "," << r.median_ms << ","
      << r.min_ms << "," << r.rmse_pct << "," << r.max_abs_pct << "," << r.samples << "," << r.samples_skipped
      << "," << r.rays_terminated_early << "," << r.ert_change_pct << "," << r.same_as_without_ess << ","
      << r.ess_build_ms << "," << r.median_wall_ms << "," << r.median_cpu_ms << ","
      << (r.peer.empty() ? to_string(r.config.classify) : "") << "," << (r.peer.empty() && r.config.jitter) << ","
      << r.peer << "," << r.ring_pct << "\n";
  return o.str();
}

std::vector<std::string> speed_accuracy_summary(const std::vector<SpeedAccuracyRow>& rows) {
  std::vector<std::string> lines;
  for (const auto& scene : scenes_of(rows)) {
    std::ostringstream o;
    o.precision(3);
    auto flush = [&] {
      lines.push_back(o.str());
      o.str("");
      o << "    ";
    };
    double step = 0.5;
    for (const auto& r : rows)
      if (r.scene == scene) step = r.default_step_voxels;
    const SpeedAccuracyConfig dc = default_config(step);
    SpeedAccuracyConfig bare_c = dc;
    bare_c.ess = false;
    bare_c.ert = 1.0;
    const auto* def = find_row(rows, scene, dc);
    const auto* bare = find_row(rows, scene, bare_c);
    if (def) {
      o << scene << ": default (" << def->config.label() << ") RMSE " << def->rmse_pct << " %, max "
        << def->max_abs_pct << " %, rings " << def->ring_pct << " %, " << def->median_ms << " ms";
      if (bare) {
        flush();
        o << "without ESS and ERT " << bare->median_ms << " ms (" << bare->median_ms / def->median_ms
          << "x), largest change " << def->ert_change_pct << " % (ERT bound 1 %)";
      }
      // The rings of a fixed sampling phase against the per-pixel jitter, same step otherwise.
      // (Point samples at the default step: the rows that have both phases.)
      SpeedAccuracyConfig fixed_c = dc, jit_c = dc;
      fixed_c.classify = jit_c.classify = SegmentClassification::point;
      fixed_c.jitter = false;
      jit_c.jitter = true;
      const auto* fixed = find_row(rows, scene, fixed_c);
      const auto* jit = find_row(rows, scene, jit_c);
      if (fixed && jit) {
        flush();
        o << "rings (coherent error, <= 0: none): fixed phase " << fixed->ring_pct << " %, jitter " << jit->ring_pct
          << " % (RMSE " << fixed->rmse_pct << " -> " << jit->rmse_pct << " %)";
      }
    }
    const SpeedAccuracyRow* best = nullptr;
    for (const auto& r : rows)
      if (r.scene == scene && r.peer.empty() && r.rmse_pct <= 0.5 && (!best || r.median_ms < best->median_ms))
        best = &r;
    flush();
    if (best)
      o << "fastest with RMSE <= 0.5 %: " << best->config.label() << " (" << best->median_ms << " ms, "
        << best->rmse_pct << " %)";
    else o << "no setting reaches RMSE <= 0.5 %";
    // VTK's points, when measured: its best error and its fastest under 0.5 %.
    const SpeedAccuracyRow *vtk_best = nullptr, *vtk_fast = nullptr;
    for (const auto& r : rows) {
      if (r.scene != scene || r.peer.empty()) continue;
      if (!vtk_best || r.rmse_pct < vtk_best->rmse_pct) vtk_best = &r;
      if (r.rmse_pct <= 0.5 && (!vtk_fast || r.median_ms < vtk_fast->median_ms)) vtk_fast = &r;
    }
    if (vtk_best) {
      flush();
      o << vtk_best->peer << ": lowest RMSE " << vtk_best->rmse_pct << " % at " << step_text(vtk_best->config.step_voxels)
        << " voxel (" << vtk_best->median_ms << " ms, its mapper's time)";
      if (vtk_fast)
        o << "; fastest with RMSE <= 0.5 %: " << step_text(vtk_fast->config.step_voxels) << " voxel ("
          << vtk_fast->median_ms << " ms)";
      else o << "; none under 0.5 % (8-bit output: ~0.1 % quantisation alone)";
    }
    bool all_same = true;
    for (const auto& r : rows)
      if (r.scene == scene) all_same = all_same && r.same_as_without_ess;
    for (const auto& r : rows)
      if (r.scene == scene && r.peer.empty()) {
        o << "; ESS bricks built once: " << r.ess_build_ms << " ms";
        break;
      }
    o << "; ESS images " << (all_same ? "bitwise identical" : "DIFFER") << " to ESS off";
    flush();
    // The Pareto front of time against RMSE: the settings worth choosing, fastest first.
    std::vector<const SpeedAccuracyRow*> mine;
    std::vector<double> xs, ys;
    for (const auto& r : rows)
      if (r.scene == scene && r.peer.empty()) {
        mine.push_back(&r);
        xs.push_back(r.rmse_pct);
        ys.push_back(r.median_ms);
      }
    auto front = pareto_front(xs, ys);
    std::reverse(front.begin(), front.end());
    o << "Pareto (time vs RMSE):";
    for (std::size_t i = 0; i < front.size(); ++i) {
      if (i > 0 && i % 5 == 0) flush();
      o << " " << mine[front[i]]->config.label() << " (" << mine[front[i]]->median_ms << " ms, "
        << mine[front[i]]->rmse_pct << " %)" << (i + 1 < front.size() ? ";" : "");
    }
    lines.push_back(o.str());
  }
  return lines;
}

Chart speed_accuracy_chart(const std::vector<SpeedAccuracyRow>& rows, std::vector<std::string> notes,
                           bool cpu_time) {
  Chart chart;
  chart.title = "RenderVox speed against accuracy (reference: step 1/16 voxel)";
  chart.notes = std::move(notes);
  const std::map<double, std::string> step_color = {
      {4.0, "#9467bd"}, {2.0, "#1f77b4"}, {1.0, "#2ca02c"}, {0.5, "#ff7f0e"}, {0.25, "#8c564b"}};
  auto shape_of = [](const SpeedAccuracyRow& r) {
    if (!r.peer.empty()) return 6;  // VTK: a cross
    if (r.config.classify == SegmentClassification::preintegrated) return r.config.jitter ? 5 : 3;
    if (r.config.classify == SegmentClassification::adaptive) return 7;
    if (r.config.jitter) return 4;
    return r.config.ert >= 1.0 ? 0 : r.config.ert >= 0.99 ? 1 : 2;
  };
  for (const auto& scene : scenes_of(rows))
    for (int metric = 0; metric < 2; ++metric) {
      ChartPanel p;
      p.title = scene + (metric == 0 ? ": RMSE" : ": max abs error");
      p.x_label = metric == 0 ? "RMSE against reference (% of full scale, log)"
                              : "max abs error against reference (% of full scale, log)";
      p.y_label = cpu_time ? "frame CPU time (ms, median, log)" : "frame time (ms, wall clock, median, log)";
      for (const auto& r : rows) {
        if (r.scene != scene) continue;
        ChartPoint pt;
        pt.x = std::max(metric == 0 ? r.rmse_pct : r.max_abs_pct, 1e-4);
        pt.y = r.median_ms;
        pt.label = r.peer.empty() ? r.config.label() : "VTK " + step_text(r.config.step_voxels) + "v";
        pt.style.color = step_color.count(r.config.step_voxels) ? step_color.at(r.config.step_voxels) : "#7f7f7f";
        pt.style.filled = r.config.opacity_correction;
        pt.style.shape = shape_of(r);
        p.points.push_back(pt);
      }
      chart.panels.push_back(std::move(p));
    }
  for (const auto& [step, color] : step_color)
    chart.legend.push_back({"step " + step_text(step) + " voxel", {color, true, 0}, false});
  chart.legend.push_back({"ERT off (1.0)", {"#333", true, 0}, false});
  chart.legend.push_back({"ERT 0.99", {"#333", true, 1}, false});
  chart.legend.push_back({"ERT 0.9", {"#333", true, 2}, false});
  chart.legend.push_back({"jitter (ERT 0.99)", {"#333", true, 4}, false});
  chart.legend.push_back({"pre-integrated (ERT 0.99)", {"#333", true, 3}, false});
  chart.legend.push_back({"pre-integrated + jitter (ERT 0.99)", {"#333", true, 5}, false});
  chart.legend.push_back({"adaptive + jitter (ERT 0.99)", {"#333", true, 7}, false});
  chart.legend.push_back({"VTK fixed-point ray caster (8-bit output)", {"#333", true, 6}, false});
  chart.legend.push_back({"filled: opacity correction on; hollow: off", {"#333", false, 0}, false});
  chart.legend.push_back({"Pareto front (ringed points: best time for their error)", {"#d62728", false, 0}, true});
  chart.legend.push_back({"labels: step, oc/no-oc, ess (skipping on), ERT", {"#ffffff", false, 0}, false});
  return chart;
}

}  // namespace rvx
