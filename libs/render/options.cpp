#include "render/options.h"

#include <charconv>
#include <cmath>
#include <sstream>

namespace rvx {

std::optional<double> parse_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  std::size_t used = 0;
  double v;
  try {
    v = std::stod(text, &used);
  } catch (...) {
    return std::nullopt;
  }
  if (used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> parse_int(const std::string& text) {
  int v = 0;
  const auto* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

std::optional<glm::vec3> parse_hex_color(const std::string& text) {
  if (text.size() != 7 || text[0] != '#') return std::nullopt;
  glm::vec3 c;
  for (int i = 0; i < 3; ++i) {
    const std::string byte = text.substr(1 + 2 * i, 2);
    if (byte.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) return std::nullopt;
    c[i] = float(std::stoi(byte, nullptr, 16)) / 255.f;
  }
  return c;
}

namespace {

std::string set_number(double& field, const std::string& v, double lo, double hi, const char* what) {
  const auto x = parse_number(v);
  if (!x || *x < lo || *x > hi) {
    std::ostringstream o;
    o << "expected " << what << " between " << lo << " and " << hi << ", got '" << v << "'";
    return o.str();
  }
  field = *x;
  return {};
}

std::vector<OptionSpec> make_specs() {
  std::vector<OptionSpec> s;
  s.push_back({"--volume", "PATH", "volume: DICOM folder or file, NIfTI (.nii, .nii.gz) or MetaImage (.mha, .mhd)",
               [](RenderJob& j, const std::string& v) {
                 j.scene.volume_path = v;
                 j.scene.demo = false;
                 return std::string();
               }});
  s.push_back({"--series", "UID", "DICOM series of the --volume folder (see rvx series)",
               [](RenderJob& j, const std::string& v) {
                 if (v.empty()) return std::string("expected a SeriesInstanceUID");
                 j.scene.series_uid = v;
                 return std::string();
               }});
  s.push_back({"--mesh", "PATH", "add a mesh (OFF, OBJ, STL, PLY) in patient mm; repeatable",
               [](RenderJob& j, const std::string& v) {
                 j.scene.demo = false;
                 j.scene.meshes.push_back({v, std::nullopt, std::nullopt, {}});
                 return std::string();
               }});
  s.push_back({"--mesh-color", "#RRGGBB", "colour of the --mesh before it",
               [](RenderJob& j, const std::string& v) {
                 if (j.scene.meshes.empty()) return std::string("must follow a --mesh");
                 auto c = parse_hex_color(v);
                 if (!c) return "expected #RRGGBB, got '" + v + "'";
                 j.scene.meshes.back().color = *c;
                 return std::string();
               }});
  s.push_back({"--mesh-transform", "t=x,y,z;r=rx,ry,rz;s=k|FILE",
               "place the --mesh before it: scale, rotate (deg, x then y then z), translate (mm); "
               "or a file with a 4x4 matrix",
               [](RenderJob& j, const std::string& v) {
                 if (j.scene.meshes.empty()) return std::string("must follow a --mesh");
                 if (v.empty()) return std::string("expected a placement");
                 j.scene.meshes.back().transform = v;
                 return std::string();
               }});
  s.push_back({"--mesh-opacity", "A", "opacity 0..1 of the --mesh before it",
               [](RenderJob& j, const std::string& v) {
                 if (j.scene.meshes.empty()) return std::string("must follow a --mesh");
                 double a = 1.0;
                 if (auto why = set_number(a, v, 0.0, 1.0, "an opacity"); !why.empty()) return why;
                 j.scene.meshes.back().opacity = float(a);
                 return std::string();
               }});
  s.push_back({"--tf", "PRESET|FILE.json",
               "classification table: a preset (ct-bone, ct-soft-tissue, ct-skin, ct-lung, ct-vessels, "
               "mr-brain, mr-skin) or a JSON file",
               [](RenderJob& j, const std::string& v) {
                 j.scene.transfer_function_path = v;
                 return std::string();
               }});
  s.push_back({"--window", "W", "window width: stretch the table's range onto [L-W/2, L+W/2] "
               "(no --tf: greyscale ramp)",
               [](RenderJob& j, const std::string& v) {
                 double w = 0.0;
                 if (auto why = set_number(w, v, 1e-6, 1e7, "a window width"); !why.empty()) return why;
                 j.scene.window = w;
                 return std::string();
               }});
  s.push_back({"--level", "L", "window centre (level), in the volume's units (HU for CT)",
               [](RenderJob& j, const std::string& v) {
                 double l = 0.0;
                 if (auto why = set_number(l, v, -1e7, 1e7, "a level"); !why.empty()) return why;
                 j.scene.level = l;
                 return std::string();
               }});
  s.push_back({"--labels", "PATH", "label volume (NIfTI) segmenting --volume; resampled onto its grid",
               [](RenderJob& j, const std::string& v) {
                 j.scene.labels_path = v;
                 return std::string();
               }});
  s.push_back({"--label-table", "FILE", "labels' names, colours, visibility: JSON, or mricron .txt/.lut",
               [](RenderJob& j, const std::string& v) {
                 j.scene.label_table_path = v;
                 return std::string();
               }});
  s.push_back({"--background", "#RRGGBB", "background colour (default #000000)",
               [](RenderJob& j, const std::string& v) {
                 auto c = parse_hex_color(v);
                 if (!c) return "expected #RRGGBB, got '" + v + "'";
                 j.scene.background = *c;
                 return std::string();
               }});
  s.push_back({"--size", "WxH", "image size in pixels (default 512x512)",
               [](RenderJob& j, const std::string& v) {
                 const auto x = v.find('x');
                 const auto w = x == std::string::npos ? std::nullopt : parse_int(v.substr(0, x));
                 const auto h = x == std::string::npos ? std::nullopt : parse_int(v.substr(x + 1));
                 if (!w || !h || *w <= 0 || *h <= 0 || *w > 16384 || *h > 16384)
                   return "expected WxH with 1..16384 pixels per side, got '" + v + "'";
                 j.camera.width = *w;
                 j.camera.height = *h;
                 return std::string();
               }});
  s.push_back({"--azimuth", "DEG", "turn about the patient's superior axis (0: anterior view)",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.camera.azimuth_deg, v, -3600.0, 3600.0, "degrees");
               }});
  s.push_back({"--elevation", "DEG", "raise the camera toward superior",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.camera.elevation_deg, v, -90.0, 90.0, "degrees");
               }});
  s.push_back({"--zoom", "F", "magnification (1: the scene fills the image)",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.camera.zoom, v, 1e-3, 1e3, "a zoom factor");
               }});
  s.push_back({"--projection", "parallel|perspective", "projection (default parallel)",
               [](RenderJob& j, const std::string& v) {
                 if (v == "parallel") j.camera.projection = Projection::parallel;
                 else if (v == "perspective") j.camera.projection = Projection::perspective;
                 else return "expected parallel or perspective, got '" + v + "'";
                 return std::string();
               }});
  s.push_back({"--fov", "DEG", "perspective field of view (default 30)",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.camera.fov_deg, v, 0.5, 179.0, "degrees");
               }});
  s.push_back({"--method", "brute|rects|grid", "surface intersection method (default grid)",
               [](RenderJob& j, const std::string& v) {
                 if (v == "brute") j.settings.method = SurfaceMethod::brute;
                 else if (v == "rects") j.settings.method = SurfaceMethod::rects;
                 else if (v == "grid") j.settings.method = SurfaceMethod::grid;
                 else return "expected brute, rects or grid, got '" + v + "'";
                 return std::string();
               }});
  s.push_back({"--intersect", "badouel|watertight",
               "ray-triangle test (default badouel, as the seed paper; watertight: Woop et al. 2013)",
               [](RenderJob& j, const std::string& v) {
                 if (v == "badouel") j.settings.intersect = IntersectTest::badouel;
                 else if (v == "watertight") j.settings.intersect = IntersectTest::watertight;
                 else return "expected badouel or watertight, got '" + v + "'";
                 return std::string();
               }});
  s.push_back({"--cells", "N", "viewport cells for --method grid (default: a cost model over the mean rectangle size and the objects' projected area, viewport_grid.h)",
               [](RenderJob& j, const std::string& v) {
                 const auto n = parse_int(v);
                 if (!n || *n <= 0 || *n > 16777216) return "expected a positive cell count, got '" + v + "'";
                 j.settings.cells = *n;
                 return std::string();
               }});
  s.push_back({"--step", "MM", "volume sample step (default: half the smallest voxel spacing)",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.settings.step_mm, v, 1e-3, 100.0, "a step in mm");
               }});
  s.push_back({"--ert", "THRESHOLD", "early ray termination opacity (default 0.99; 1 switches it off)",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.settings.ert_threshold, v, 0.01, 1.0, "an opacity");
               }});
  s.push_back({"--no-opacity-correction", nullptr, "composite split samples whole (for comparison)",
               [](RenderJob& j, const std::string&) {
                 j.settings.opacity_correction = false;
                 return std::string();
               }});
  s.push_back({"--no-ess", nullptr, "no empty-space skipping (same image, slower; for comparison)",
               [](RenderJob& j, const std::string&) {
                 j.settings.empty_space_skipping = false;
                 return std::string();
               }});
  s.push_back({"--shading", nullptr, "Phong lighting: volume gradient normals, mesh face normals "
               "(default: flat)",
               [](RenderJob& j, const std::string&) {
                 j.settings.shading = true;
                 return std::string();
               }});
  s.push_back({"--threads", "N", "worker threads (default: all cores)",
               [](RenderJob& j, const std::string& v) {
                 const auto n = parse_int(v);
                 if (!n || *n <= 0 || *n > 1024) return "expected a positive thread count, got '" + v + "'";
                 j.settings.threads = *n;
                 return std::string();
               }});
  s.push_back({"--stats", "FILE.json", "write the frame's counts and times as JSON",
               [](RenderJob& j, const std::string& v) {
                 j.stats_path = v;
                 return std::string();
               }});
  s.push_back({"-o", "OUT.png", "output image (required)",
               [](RenderJob& j, const std::string& v) {
                 j.output_path = v;
                 return std::string();
               }});
  return s;
}

}  // namespace

const std::vector<OptionSpec>& render_option_specs() {
  static const std::vector<OptionSpec> specs = make_specs();
  return specs;
}

Result<RenderJob> parse_render_args(const std::vector<std::string>& args) {
  RenderJob job;
  job.scene.demo = true;  // no scene arguments: the embedded demo
  const auto& specs = render_option_specs();
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const OptionSpec* spec = nullptr;
    for (const auto& s : specs)
      if (arg == s.name) spec = &s;
    if (!spec) return Error{arg + ": unknown option (see rvx render --help)"};
    std::string value;
    if (spec->value) {
      if (i + 1 >= args.size()) return Error{arg + ": missing value " + spec->value};
      value = args[++i];
    }
    if (auto why = spec->apply(job, value); !why.empty()) return Error{arg + ": " + why};
  }
  if (job.output_path.empty()) return Error{"-o: an output file is required"};
  return job;
}

std::string render_options_usage() {
  std::ostringstream o;
  for (const auto& s : render_option_specs()) {
    std::string left = std::string(s.name) + (s.value ? std::string(" ") + s.value : "");
    o << "  " << left;
    if (left.size() >= 34) o << "\n  " << std::string(34, ' ');  // long names: help on its own line
    for (std::size_t pad = left.size(); pad < 34; ++pad) o << ' ';
    o << s.help << "\n";
  }
  return o.str();
}

}  // namespace rvx
