#include "bench/beams_bench.h"

#include "bench/machine_load.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <ostream>
#include <vector>

#include "bench/ct_phantom.h"
#include "bench/method_run.h"
#include "bench/table_text.h"
#include "render/caster.h"
#include "render/frame_cache.h"
#include "scene/beam.h"
#include "scene/classification.h"
#include "scene/scene.h"

namespace rvx {
namespace {

using json = nlohmann::json;

// The isocentre: the middle of the brain of the clinical head CT.
const glm::dvec3 kIsocenter(0.0, 0.0, 30.0);

Beam jaw_beam(int number, double gantry_deg, double couch_deg) {
  Beam b;
  b.number = number;
  b.name = "beam " + std::to_string(number);
  BeamControlPoint cp;
  cp.gantry_deg = gantry_deg;
  cp.couch_deg = couch_deg;
  cp.isocenter_mm = kIsocenter;
  cp.x1_mm = -30.0;
  cp.x2_mm = 35.0;
  cp.y1_mm = -25.0;
  cp.y2_mm = 30.0;
  b.control_points.push_back(cp);
  return b;
}

// 60 leaf pairs of 5 mm (a Millennium-like bank, -150..150 mm), all open, shaped to an ellipse
// 80 mm wide and 296 mm long with a little asymmetry, so no two neighbours are alike: none
// merge, and the outline has a step at every pair (the most faces such a beam can have).
Beam mlc_beam(int number) {
  Beam b = jaw_beam(number, 45.0, 0.0);
  b.name = "MLC 60";
  MlcGeometry mlc;
  for (int i = 0; i <= 60; ++i) mlc.boundaries_mm.push_back(-150.0 + 5.0 * i);
  b.mlc = mlc;
  BeamControlPoint& cp = b.control_points[0];
  cp.x1_mm = cp.y1_mm = -150.0;
  cp.x2_mm = cp.y2_mm = 150.0;
  std::vector<double> bank1(60), bank2(60);
  for (int i = 0; i < 60; ++i) {
    const double y = -150.0 + 5.0 * i + 2.5;
    const double half = 1.0 + 40.0 * std::sqrt(std::max(0.0, 1.0 - (y / 148.0) * (y / 148.0)));
    bank1[std::size_t(i)] = -half - 0.3 * (i % 3);
    bank2[std::size_t(i)] = half + 0.2 * (i % 4);
  }
  cp.leaves_mm = bank1;
  cp.leaves_mm.insert(cp.leaves_mm.end(), bank2.begin(), bank2.end());
  return b;
}

struct Case {
  std::string name;
  std::vector<Beam> beams;
};

// Highlighting only (surfaces off, their hits still decide inside): the volume is sampled as
// without beams, so the difference is what the beams cost. Drawn surfaces (opacity 0.25 per
// crossing) also stop rays earlier, which makes frames faster, not slower: shown in a row of
// their own.
std::vector<Case> cases() {
  auto highlight_only = [](std::vector<Beam> beams) {
    for (Beam& b : beams) b.show_surface = false;
    return beams;
  };
  std::vector<Beam> four, nine;
  for (int i = 0; i < 4; ++i) four.push_back(jaw_beam(i + 1, 45.0 + 90.0 * i, 0.0));
  for (int i = 0; i < 9; ++i) nine.push_back(jaw_beam(i + 1, 40.0 * i, i % 3 == 2 ? 30.0 : 0.0));
  return {{"no beams", {}},
          {"1 beam", highlight_only({jaw_beam(1, 90.0, 0.0)})},
          {"4 beams", highlight_only(four)},
          {"9 beams", highlight_only(nine)},
          {"MLC, 60 leaf pairs", highlight_only({mlc_beam(1)})},
          {"4 beams + surfaces", four}};
}

ClinicalCtOptions ct_options(bool quick) {
  ClinicalCtOptions ct;
  if (quick) {
    ct.dims = {256, 256, 150};
    ct.spacing_mm = {0.9, 0.9, 1.2};
  }
  return ct;
}

}  // namespace

Volume beams_bench_ct(bool quick) { return make_clinical_head_ct(ct_options(quick)); }

Result<std::string> run_beams_bench(const BeamsBenchOptions& o, std::ostream& out, std::ostream& log) {
  const ClinicalCtOptions ct = ct_options(o.quick);
  log << "beams bench: generating a " << ct.dims.x << "x" << ct.dims.y << "x" << ct.dims.z << " head CT ...\n"
      << std::flush;
  Scene base;
  base.volume = beams_bench_ct(o.quick);
  base.transfer_function = *preset_transfer_function("ct-bone", -1024.0, 3071.0);

  Camera camera;
  camera.width = camera.height = o.quick ? 360 : 720;
  camera.azimuth_deg = 30.0;
  camera.elevation_deg = 15.0;
  RenderSettings settings;
  settings.shading = true;
  settings.threads = o.threads;
  const int rounds = o.rounds > 0 ? o.rounds : (o.quick ? 5 : 9);

  struct Run {
    Case c;
    Scene scene;
    FrameCache cache;
    std::vector<double> ms;
    RenderStats last;
  };
  std::vector<Run> runs;
  for (Case& c : cases()) {
    Run& r = runs.emplace_back();
    r.scene = base;
    r.scene.beams = c.beams;
    for (const Beam& b : r.scene.beams)
      if (auto why = b.validate(); !why.empty()) return Error{"beams bench: " + b.name + ": " + why};
    update_beam_surfaces(r.scene);
    r.c = std::move(c);
  }
  // One frame of each first (the per-volume one-time work, kept in each case's cache), then the
  // rounds.
  Image image;
  for (int round = -1; round < rounds; ++round) {
    log << "beams bench: round " << round + 1 << " of " << rounds << "\n" << std::flush;
    for (Run& r : runs) {
      RenderSettings s = settings;
      s.cache = &r.cache;
      auto st = render(r.scene, camera, s, image);
      if (!st) return Error{"beams bench: " + r.c.name + ": " + st.error()};
      r.last = *st;
      if (round >= 0) r.ms.push_back(st->render_ms);
    }
  }

  const double none_ms = median(runs[0].ms);
  json j;
  j["volume"] = {ct.dims.x, ct.dims.y, ct.dims.z};
  j["spacing_mm"] = {ct.spacing_mm.x, ct.spacing_mm.y, ct.spacing_mm.z};
  j["viewport"] = camera.width;
  j["rounds"] = rounds;
  j["threads"] = runs[0].last.threads;
  j["load"] = load_average();
  out << "Beams in a " << ct.dims.x << "x" << ct.dims.y << "x" << ct.dims.z << " head CT (ct-bone, shaded), "
      << camera.width << "x" << camera.height << ", " << runs[0].last.threads << " threads, grid/"
      << runs[0].last.intersect << "; every beam highlighted (tint 0.35), surfaces off but in the last row (0.25 per "
      << "crossing); interleaved, medians of " << rounds << " (load " << load_average() << ")\n"
      << "  on beams: the frame's excess over no beams; beam hits: the caster's ray-triangle time (CPU, all threads)\n"
      << "  over the frame's CPU time\n";
  out << cell("case", 20) << cell("beams", 7) << cell("beam faces", 12) << cell("frame", 11) << cell("vs none", 9)
      << cell("on beams", 10) << cell("beam hits", 11) << cell("hits/ray", 10) << cell("samples", 12) << "\n";
  for (const Run& r : runs) {
    const double ms = median(r.ms);
    const double ratio = none_ms > 0.0 ? ms / none_ms : 0.0;
    const double share = ms > 0.0 ? std::max(0.0, ms - none_ms) / ms : 0.0;
    const double hits = r.last.rays ? double(r.last.intercepted_faces) / double(r.last.rays) : 0.0;
    const double cpu_ms = ms * std::max(1, r.last.threads);
    const double geometry_share = cpu_ms > 0.0 ? r.last.geometry_ms / cpu_ms : 0.0;
    out << cell(r.c.name, 20) << cell(std::to_string(r.last.beams), 7) << cell(thousands(double(r.last.beam_faces)), 12)
        << cell(fixed(ms, 1) + " ms", 11) << cell(fixed(ratio, 3), 9) << cell(fixed(100.0 * share, 1) + " %", 10)
        << cell(fixed(100.0 * geometry_share, 1) + " %", 11) << cell(fixed(hits, 2), 10)
        << cell(thousands(double(r.last.samples)), 12) << "\n";
    j["cases"].push_back({{"case", r.c.name},
                          {"beams", r.last.beams},
                          {"beams_highlighted", r.last.beams_highlighted},
                          {"beam_faces", r.last.beam_faces},
                          {"frame_ms", ms},
                          {"frame_ms_all", r.ms},
                          {"over_no_beams", ratio},
                          {"share_on_beams", share},
                          {"beam_hit_share_of_cpu", geometry_share},
                          {"surfaces", r.c.beams.empty() || r.c.beams[0].show_surface},
                          {"hits_per_ray", hits},
                          {"samples", r.last.samples}});
  }
  const double four = none_ms > 0.0 ? median(runs[2].ms) / none_ms : 0.0;
  const double four_drawn = none_ms > 0.0 ? median(runs[5].ms) / none_ms : 0.0;
  const bool met = four <= 1.15 && four_drawn <= 1.15;
  out << "target: 4 beams with highlighting within 15 % of no beams: " << fixed(100.0 * (four - 1.0), 1)
      << " % (surfaces drawn: " << fixed(100.0 * (four_drawn - 1.0), 1) << " %) (" << (met ? "met" : "missed") << ")\n";
  j["target_4_beams_within"] = 0.15;
  j["four_beams_over_none"] = four;
  j["four_beams_with_surfaces_over_none"] = four_drawn;
  j["target_met"] = met;
  return j.dump(2);
}

}  // namespace rvx
