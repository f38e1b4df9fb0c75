#include "bench/paper_report.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <thread>

#include "bench/table_text.h"

namespace rvx {
namespace {

using json = nlohmann::json;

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
const char* const kMethods[] = {"brute", "rects", "grid"};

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

json to_json(const EmbreeRun& e) {
  return {{"build_ms", e.build_ms}, {"trace_ms", e.trace_ms}, {"hits", e.hits}, {"rays", e.rays}};
}

}  // namespace

PaperReport::PaperReport(std::ostream& out, bool quick) : out_(out) {
  json_["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()}};
  json_["quick"] = quick;
}

void PaperReport::data(const PaperBenchData& d) {
  const auto& dims = d.brain.geometry.dims;
  json_["data"] = {{"brain", d.brain_path},
                   {"brain_dims", {dims.x, dims.y, dims.z}},
                   {"head", d.head_path},
                   {"mesh_cache", d.mesh_cache_dir},
                   {"load_ms", d.load_ms}};
  out_ << "Data: brain " << dims.x << "x" << dims.y << "x" << dims.z
       << " voxels (ch2bet cropped to its non-zero box; the paper: 102x161x175), head meshes";
  for (const auto& h : d.heads) {
    out_ << " " << h.triangles.size();
    json_["data"]["head_faces"].push_back(h.triangles.size());
  }
  out_ << " faces (loaded in " << fixed(d.load_ms / 1000.0, 1) << " s)\n";
}

void PaperReport::camera(const Camera& cam) {
  json_["camera"] = {{"zoom", cam.zoom}, {"azimuth_deg", cam.azimuth_deg}, {"elevation_deg", cam.elevation_deg},
                     {"projection", "parallel"}};
}

void PaperReport::paper_tables(const PaperTableRuns& runs) {
  std::ostream& out = out_;
  const auto& t1 = runs.at(9184);
  out << "\nTable 1: 9,184 faces, 360x360, 1,024 cells. Ours (this machine, "
      << std::thread::hardware_concurrency() << " threads) beside the paper (Pentium II 300 MHz)\n";
  out << cell("", 26) << cell("brute", 16) << cell("paper", 15) << cell("rects", 16) << cell("paper", 15)
      << cell("grid", 16) << cell("paper", 15) << "\n";
  auto row = [&](const char* name, auto ours, auto paper) {
    out << cell(name, 26);
    for (const char* m : kMethods) out << cell(ours(t1.at(m)), 16) << cell(paper(kPaperTable1.at(m)), 15);
    out << "\n";
  };
  row("total time", [](const MethodRun& r) { return fixed(r.total_ms, 1) + " ms"; },
      [](const PaperRow& p) { return fixed(p.total_s, 1) + " s"; });
  row("geometry only", [](const MethodRun& r) { return fixed(r.geometry_ms, 2) + (r.pass_stride > 1 ? " ms*" : " ms"); },
      [](const PaperRow& p) { return fixed(p.geometry_s, 1) + " s"; });
  row("geometry share", [](const MethodRun& r) { return fixed(100.0 * r.geometry_ms / r.total_ms, 1) + " %"; },
      [](const PaperRow& p) { return fixed(100.0 * p.geometry_s / p.total_s, 1) + " %"; });
  row("pixel x rect tests", [](const MethodRun& r) { return r.method == "brute" ? std::string("-") : thousands(double(r.pixel_rect_tests)); },
      [](const PaperRow& p) { return thousands(p.pixel_rect_tests); });
  row("ray x face tests", [](const MethodRun& r) { return thousands(double(r.ray_face_tests)); },
      [](const PaperRow& p) { return thousands(p.ray_face_tests); });
  row("intercepted faces", [](const MethodRun& r) { return thousands(double(r.intercepted)); },
      [](const PaperRow& p) { return thousands(p.intercepted); });
  const MethodRun& bt = t1.at("brute");
  row("speed-up total", [&](const MethodRun& r) { return fixed(bt.total_ms / r.total_ms, 1) + "x"; },
      [&](const PaperRow& p) { return fixed(kPaperTable1.at("brute").total_s / p.total_s, 1) + "x"; });
  row("speed-up geometry", [&](const MethodRun& r) { return fixed(bt.geometry_ms / r.geometry_ms, 1) + "x"; },
      [&](const PaperRow& p) { return fixed(kPaperTable1.at("brute").geometry_s / p.geometry_s, 1) + "x"; });
  if (t1.at("brute").pass_stride > 1)
    out << "  (* geometry timed on every " << t1.at("brute").pass_stride << "th ray and scaled, --quick)\n";
  out << cell("faces prep (once/scene)", 26) << "  " << fixed(t1.at("grid").faces_prepare_ms, 2) << " ms, not in the frame\n";
  out << cell("rays cast / skipped", 26) << "  " << thousands(double(t1.at("grid").rays)) << " / "
      << thousands(double(360 * 360 - t1.at("grid").rays)) << " (the paper's brute count implies "
      << thousands(1043449344.0 / 9184.0) << " rays)\n";

  out << "\nTable 2: total time per frame, 360x360, 1,024 cells (ours ms | paper s)\n";
  out << cell("faces", 10);
  for (const char* m : kMethods) out << cell(m, 14) << cell("paper", 10);
  out << "\n";
  for (std::size_t f : kPaperFaceCounts) {
    out << cell(thousands(double(f)), 10);
    for (const char* m : kMethods)
      out << cell(fixed(runs.at(f).at(m).total_ms, 1) + " ms", 14) << cell(fixed(kPaperTable2.at(m).at(f), 1) + " s", 10);
    out << "\n";
  }
  out << cell("growth", 10);
  for (const char* m : kMethods) {
    const double g = 100.0 * (runs.at(9184).at(m).total_ms / runs.at(564).at(m).total_ms - 1.0);
    const double p = 100.0 * (kPaperTable2.at(m).at(9184) / kPaperTable2.at(m).at(564) - 1.0);
    out << cell(fixed(g, 0) + " %", 14) << cell(fixed(p, 0) + " %", 10);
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
      json_["paper_runs"].push_back(j);
    }
}

void PaperReport::embree_beside_grid(const std::vector<EmbreeBesideGrid>& rows) {
  std::ostream& out = out_;
  out << "\nEmbree 3 all hits (intersect filter records and rejects every hit) on the same rays, 360x360\n";
  out << cell("faces", 10) << cell("BVH build", 12) << cell("trace", 12) << cell("hits", 12) << cell("grid geometry", 16)
      << cell("grid trace", 12) << cell("grid hits", 12) << cell("grid(heur) geom", 17) << cell("cell px", 9) << "\n";
  for (const EmbreeBesideGrid& row : rows) {
    const MethodRun& h = row.heuristic;
    json j = to_json(h);
    j["faces"] = row.faces;
    j["viewport"] = 360;
    j["heuristic_cells"] = true;
    j["geometry_pass_only"] = true;
    json_["paper_runs_heuristic_cells"].push_back(j);
    const double cell_px = std::sqrt(360.0 * 360.0 / double(std::max<std::uint64_t>(h.cells, 1)));
    if (!row.embree) {
      out << cell(thousands(double(row.faces)), 10) << "  (Embree not built in)\n";
      continue;
    }
    const EmbreeRun& e = *row.embree;
    json ej = to_json(e);
    ej["faces"] = row.faces;
    ej["viewport"] = 360;
    ej["grid1024_geometry_ms"] = row.grid_geometry_ms;
    ej["grid_heuristic_geometry_ms"] = h.geometry_ms;
    out << cell(thousands(double(row.faces)), 10) << cell(fixed(e.build_ms, 2) + " ms", 12)
        << cell(fixed(e.trace_ms, 2) + " ms", 12) << cell(thousands(double(e.hits)), 12)
        << cell(fixed(row.grid_geometry_ms, 2) + " ms", 16) << cell(fixed(row.grid_trace_ms, 2) + " ms", 12)
        << cell(thousands(double(row.grid_intercepted)), 12) << cell(fixed(h.geometry_ms, 2) + " ms", 17)
        << cell(fixed(cell_px, 1), 9) << "\n";
    json_["embree"].push_back(ej);
  }
}

void PaperReport::beyond_paper(const std::vector<BeyondPaperCase>& cases) {
  std::ostream& out = out_;
  out << "\nBeyond the paper: grid (cells: heuristic and 1,024), brute and rects timed on a ray sample "
         "where marked '*' (scaled to all rays)\n";
  out << cell("faces", 10) << cell("viewport", 10) << cell("grid total", 12) << cell("grid geom", 11)
      << cell("cells", 8) << cell("heur total", 12) << cell("heur geom", 11) << cell("heur cells", 11)
      << cell("rects geom", 13) << cell("brute geom", 14) << cell("embree b+t", 16) << cell("faces prep", 12) << "\n";
  for (const BeyondPaperCase& c : cases) {
    const MethodRun &grid = c.grid, &heur = c.heuristic, &rects = c.rects, &brute = c.brute;
    out << cell(thousands(double(c.faces)), 10) << cell(std::to_string(c.viewport_px), 10)
        << cell(fixed(grid.total_ms, 1), 12) << cell(fixed(grid.geometry_ms, 2), 11)
        << cell(thousands(double(grid.cells)), 8) << cell(fixed(heur.total_ms, 1), 12)
        << cell(fixed(heur.geometry_ms, 2), 11) << cell(thousands(double(heur.cells)), 11)
        << cell(fixed(rects.geometry_ms, 1) + (rects.sampled ? "*" : " "), 13)
        << cell(fixed(brute.geometry_ms, 1) + (brute.sampled ? "*" : " "), 14)
        << cell(c.embree ? fixed(c.embree->build_ms, 1) + "+" + fixed(c.embree->trace_ms, 1) : std::string("-"), 16)
        << cell(fixed(grid.faces_prepare_ms, 1), 12) << "\n";
    for (const MethodRun* r : {&grid, &heur, &rects, &brute}) {
      json j = to_json(*r);
      j["faces"] = c.faces;
      j["viewport"] = c.viewport_px;
      j["heuristic_cells"] = (r == &heur);
      json_["beyond_runs"].push_back(j);
    }
    if (c.embree) {
      json e = to_json(*c.embree);
      e["faces"] = c.faces;
      e["viewport"] = c.viewport_px;
      json_["embree"].push_back(e);
    }
  }
  out << "(times in ms; geometry = projection, rectangles, cells + tracing every ray's hits; faces prep =\n"
         " prepare_faces, view-independent, once per scene and not part of a frame)\n";
}

void PaperReport::growth(const std::vector<GrowthRow>& rows) {
  std::ostream& out = out_;
  const int reps = rows.empty() ? 0 : rows.front().small.repetitions;
  out << "\nGrowth 9,184 -> 1M faces, 360x360 (grid frames interleaved, medians of " << reps << ")\n";
  out << cell("cells", 12) << cell("9,184 f", 12) << cell("1M f", 12) << cell("growth", 10) << "\n";
  for (const GrowthRow& g : rows) {
    const MethodRun &a = g.small, &z = g.large;
    const double growth = g.growth_percent();
    out << cell(g.cells == 0 ? "heuristic" : thousands(double(g.cells)), 12) << cell(fixed(a.total_ms, 1) + " ms", 12)
        << cell(fixed(z.total_ms, 1) + " ms", 12) << cell(fixed(growth, 1) + " %", 10) << "\n";
    json_["growth_9184_to_1m"].push_back({{"cells", g.cells}, {"heuristic_cells", g.cells == 0},
                                          {"total_ms_9184", a.total_ms}, {"total_ms_1m", z.total_ms},
                                          {"geometry_ms_9184", a.geometry_ms}, {"geometry_ms_1m", z.geometry_ms},
                                          {"growth_percent", growth}, {"repetitions", a.repetitions}});
  }
}

void PaperReport::odd_rays(const OddRays& odd) {
  std::ostream& out = out_;
  out << "\nRays through closed meshes with an odd number of intersections (should be 0)\n";
  out << cell("mesh", 26) << cell("rays", 28) << cell("count", 9) << cell("badouel", 10) << cell("watertight", 12) << "\n";
  for (const OddRaysCase& c : odd.cases) {
    out << cell(c.mesh, 26) << cell(c.rays, 28) << cell(thousands(double(c.ray_count)), 9)
        << cell(thousands(double(c.badouel.odd)), 10) << cell(thousands(double(c.watertight.odd)), 12) << "\n";
    json_["odd_rays"].push_back({{"mesh", c.mesh}, {"rays", c.rays}, {"count", c.ray_count},
                                 {"boundary_edges", c.boundary_edges},
                                 {"badouel_odd", c.badouel.odd}, {"watertight_odd", c.watertight.odd},
                                 {"badouel_hits", c.badouel.hits}, {"watertight_hits", c.watertight.hits}});
  }
  out << "(head mesh boundary edges: " << odd.head_boundary_edges << "; a closed mesh has none)\n";
}

void PaperReport::targets(const PaperTableRuns& runs, const std::vector<EmbreeBesideGrid>& embree,
                          const std::vector<GrowthRow>& growth) {
  out_ << "\nTargets\n";
  auto target = [&](const std::string& what, double value, double limit, bool below, const std::string& unit) {
    const bool ok = below ? value <= limit : value >= limit;
    out_ << "  [" << (ok ? "met" : "MISSED") << "] " << what << ": " << fixed(value, 2) << unit << " ("
         << (below ? "<= " : ">= ") << fixed(limit, 2) << unit << ")\n";
    json_["targets"].push_back({{"what", what}, {"value", value}, {"limit", limit}, {"met", ok}});
  };
  const MethodRun& g9 = runs.at(9184).at("grid");
  target("9,184 faces: brute / grid geometry time", runs.at(9184).at("brute").geometry_ms / g9.geometry_ms, 100.0,
         false, "x");
  // 40 ms since the performance issue (12) tightened the paper's frame target from 50 ms.
  target("9,184 faces: 360x360 hybrid frame with grid", g9.total_ms, 40.0, true, " ms");
  target("grid total growth 564 -> 9,184 faces", 100.0 * (g9.total_ms / runs.at(564).at("grid").total_ms - 1.0), 10.0,
         true, " %");
  // The growth target is the default grid's, whose cells follow the faces; with the paper's fixed
  // 1,024 cells a cell's list, and so every ray's rectangle tests, grows with the face count
  // (shown in the growth table).
  for (const GrowthRow& g : growth)
    if (g.cells == 0)
      target("grid (heuristic cells, the default) total growth 9,184 -> 1M faces", g.growth_percent(), 50.0, true,
             " %");
  target("9,184 faces: preprocessing share of the grid frame", 100.0 * g9.frame_preprocess_ms / g9.total_ms, 5.0, true,
         " %");
  for (const EmbreeBesideGrid& e : embree) {
    if (e.faces != 9184 || !e.embree) continue;
    const double et = e.embree->trace_ms;
    target("9,184 faces: grid, 1,024 cells, geometry (preprocess incl.) / Embree all-hits trace",
           e.grid_geometry_ms / et, 1.0, true, "x");
    target("9,184 faces: grid, heuristic cells (the default), geometry (preprocess incl.) / Embree all-hits trace",
           e.heuristic.geometry_ms / et, 1.0, true, "x");
  }
}

std::string PaperReport::finish(double bench_s) {
  out_ << "\nbench finished in " << fixed(bench_s, 1) << " s\n";
  json_["bench_seconds"] = bench_s;
  return json_.dump(2);
}

}  // namespace rvx
