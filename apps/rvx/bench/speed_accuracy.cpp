#include "bench/speed_accuracy.h"

#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "render/caster.h"
#include "render/frame_cache_parts.h"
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

struct ErrorPair {
  double rmse = 0.0, max_abs = 0.0;
};

ErrorPair image_error(const Image& img, const Image& ref) {
  double sum = 0.0, worst = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ref.pixels.size(); ++i) {
    const glm::vec4 &a = img.pixels[i], &b = ref.pixels[i];
    if (!(a.a > 0.f || b.a > 0.f)) continue;
    for (int c = 0; c < 3; ++c) {
      const double d = double(a[c]) - double(b[c]);
      sum += d * d;
      worst = std::max(worst, std::abs(d));
    }
    n += 3;
  }
  return {n ? std::sqrt(sum / double(n)) : 0.0, worst};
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

const SpeedAccuracyRow* find_row(const std::vector<SpeedAccuracyRow>& rows, const std::string& scene, double step,
                                 bool oc, bool ess, double ert) {
  for (const auto& r : rows)
    if (r.scene == scene && r.config.step_voxels == step && r.config.opacity_correction == oc &&
        r.config.ess == ess && r.config.ert == ert)
      return &r;
  return nullptr;
}

std::vector<std::string> scenes_of(const std::vector<SpeedAccuracyRow>& rows) {
  std::vector<std::string> s;
  for (const auto& r : rows)
    if (std::find(s.begin(), s.end(), r.scene) == s.end()) s.push_back(r.scene);
  return s;
}

}  // namespace

std::string SpeedAccuracyConfig::label() const {
  return step_text(step_voxels) + "v " + (opacity_correction ? "oc" : "no-oc") + (ess ? " ess " : " ") +
         ert_text(ert);
}

std::vector<SpeedAccuracyConfig> speed_accuracy_configs() {
  std::vector<SpeedAccuracyConfig> out;
  for (double step : {4.0, 2.0, 1.0, 0.5, 0.25})
    for (bool oc : {true, false})
      for (double ert : {1.0, 0.99, 0.9})  // 1.0 first: the others are compared with it
        for (bool ess : {false, true})     // off first: on must reproduce it bitwise
          out.push_back({step, oc, ess, ert});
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
    s.ert_threshold = 1.0;
    s.empty_space_skipping = false;
    auto st = render(scene, options.camera, s, reference);
    if (!st) return Error{name + ": reference: " + st.error()};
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
  std::map<std::tuple<double, bool, bool, double>, Image> kept;
  for (const auto& cfg : options.configs) {
    RenderSettings s = base;
    s.step_mm = cfg.step_voxels * voxel;
    s.opacity_correction = cfg.opacity_correction;
    s.empty_space_skipping = cfg.ess;
    s.ert_threshold = cfg.ert;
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
    row.config = cfg;
    row.step_mm = s.step_mm;
    row.median_ms = times[times.size() / 2];
    row.ess_build_ms = ess_build_ms;
    row.min_ms = times.front();
    row.median_wall_ms = wall[wall.size() / 2];
    row.median_cpu_ms = cpu[cpu.size() / 2];
    const ErrorPair e = image_error(img, reference);
    row.rmse_pct = 100.0 * e.rmse;
    row.max_abs_pct = 100.0 * e.max_abs;
    row.samples = last.samples;
    row.samples_skipped = last.samples_skipped;
    row.rays_terminated_early = last.rays_terminated_early;
    auto full = kept.find({cfg.step_voxels, cfg.opacity_correction, false, 1.0});
    if (full != kept.end()) row.ert_change_pct = 100.0 * max_change(img, full->second);
    if (cfg.ess) {
      auto off = kept.find({cfg.step_voxels, cfg.opacity_correction, false, cfg.ert});
      if (off != kept.end()) row.same_as_without_ess = identical(img, off->second);
    }
    if (!cfg.ess) kept[{cfg.step_voxels, cfg.opacity_correction, false, cfg.ert}] = img;
    if (options.progress) {
      std::ostringstream o;
      o << name << " " << cfg.label() << ": " << row.median_ms << " ms, RMSE " << row.rmse_pct << " %, max "
        << row.max_abs_pct << " %";
      options.progress(o.str());
    }
    rows.push_back(row);
  }
  return rows;
}

std::string speed_accuracy_csv(const std::vector<SpeedAccuracyRow>& rows) {
  std::ostringstream o;
  o << "scene,config,step_voxels,step_mm,opacity_correction,ess,ert,median_ms,min_ms,rmse_pct,max_abs_pct,"
       "samples,samples_skipped,rays_terminated_early,ert_change_pct,same_as_without_ess,ess_build_ms,"
       "median_wall_ms,median_cpu_ms\n";
  for (const auto& r : rows)
    o << r.scene << "," << r.config.label() << "," << r.config.step_voxels << "," << r.step_mm << ","
      << r.config.opacity_correction << "," << r.config.ess << "," << r.config.ert << "," << r.median_ms << ","
      << r.min_ms << "," << r.rmse_pct << "," << r.max_abs_pct << "," << r.samples << "," << r.samples_skipped
      << "," << r.rays_terminated_early << "," << r.ert_change_pct << "," << r.same_as_without_ess << ","
      << r.ess_build_ms << "," << r.median_wall_ms << "," << r.median_cpu_ms << "\n";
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
    const auto* def = find_row(rows, scene, 0.5, true, true, 0.99);
    const auto* bare = find_row(rows, scene, 0.5, true, false, 1.0);
    if (def) {
      o << scene << ": default (1/2 voxel, oc, ess, ERT .99) RMSE " << def->rmse_pct << " %, max "
        << def->max_abs_pct << " %, " << def->median_ms << " ms";
      if (bare) {
        flush();
        o << "without ESS and ERT " << bare->median_ms << " ms (" << bare->median_ms / def->median_ms
          << "x), largest change " << def->ert_change_pct << " % (ERT bound 1 %)";
      }
    }
    const SpeedAccuracyRow* best = nullptr;
    for (const auto& r : rows)
      if (r.scene == scene && r.rmse_pct <= 0.5 && (!best || r.median_ms < best->median_ms)) best = &r;
    flush();
    if (best) o << "fastest with RMSE <= 0.5 %: " << best->config.label() << " (" << best->median_ms << " ms)";
    else o << "no setting reaches RMSE <= 0.5 %";
    bool all_same = true;
    for (const auto& r : rows)
      if (r.scene == scene) all_same = all_same && r.same_as_without_ess;
    for (const auto& r : rows)
      if (r.scene == scene) {
        o << "; ESS bricks built once: " << r.ess_build_ms << " ms";
        break;
      }
    o << "; ESS images " << (all_same ? "bitwise identical" : "DIFFER") << " to ESS off";
    flush();
    // The Pareto front of time against RMSE: the settings worth choosing, fastest first.
    std::vector<const SpeedAccuracyRow*> mine;
    std::vector<double> xs, ys;
    for (const auto& r : rows)
      if (r.scene == scene) {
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
  auto shape_of = [](double ert) { return ert >= 1.0 ? 0 : ert >= 0.99 ? 1 : 2; };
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
        pt.label = r.config.label();
        pt.style.color = step_color.count(r.config.step_voxels) ? step_color.at(r.config.step_voxels) : "#7f7f7f";
        pt.style.filled = r.config.opacity_correction;
        pt.style.shape = shape_of(r.config.ert);
        p.points.push_back(pt);
      }
      chart.panels.push_back(std::move(p));
    }
  for (const auto& [step, color] : step_color)
    chart.legend.push_back({"step " + step_text(step) + " voxel", {color, true, 0}, false});
  chart.legend.push_back({"ERT off (1.0)", {"#333", true, 0}, false});
  chart.legend.push_back({"ERT 0.99", {"#333", true, 1}, false});
  chart.legend.push_back({"ERT 0.9", {"#333", true, 2}, false});
  chart.legend.push_back({"filled: opacity correction on; hollow: off", {"#333", false, 0}, false});
  chart.legend.push_back({"Pareto front (ringed points: best time for their error)", {"#d62728", false, 0}, true});
  chart.legend.push_back({"labels: step, oc/no-oc, ess (skipping on), ERT", {"#ffffff", false, 0}, false});
  return chart;
}

}  // namespace rvx
