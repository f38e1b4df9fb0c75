#include "cli/options.h"

#include <cctype>
#include <cmath>
#include <initializer_list>
#include <utility>
#include <sstream>

#include "cli/parse.h"
#include "cli/rt_spec.h"

namespace rvx {

namespace {

// A named choice: sets `field` to the value named `v`, or says which names there are.
template <class Enum>
std::string set_choice(Enum& field, const std::string& v, std::initializer_list<std::pair<const char*, Enum>> choices) {
  std::string names;
  std::size_t k = 0;
  for (const auto& [name, value] : choices) {
    if (v == name) {
      field = value;
      return {};
    }
    names += (k == 0 ? "" : k + 1 == choices.size() ? " or " : ", ") + std::string(name);
    ++k;
  }
  return "expected " + names + ", got '" + v + "'";
}

// A whole number in [lo, hi]; `what` names it in the message ("a positive thread count").
std::string set_count(int& field, const std::string& v, int lo, int hi, const char* what) {
  const auto n = parse_int(v);
  if (!n || *n < lo || *n > hi) return "expected " + std::string(what) + ", got '" + v + "'";
  field = *n;
  return {};
}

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

// Gives the options added since the last section mark their section.
void mark(std::vector<OptionSpec>& s, std::size_t& from, OptionGroup group) {
  for (; from < s.size(); ++from) s[from].group = group;
}

std::vector<OptionSpec> make_specs() {
  std::vector<OptionSpec> s;
  std::size_t marked = 0;
  s.push_back({"--scene", "scene_file", "FILE.rvxscene",
               "a scene file (see docs/scene_file.md) instead of the scene options below; camera, "
               "rendering and output options override it",
               [](RenderJob& j, const std::string& v) {
                 if (v.empty()) return std::string("expected a scene file");
                 j.scene_file = v;
                 return std::string();
               }});
  s.push_back({"--volume", "volume_path", "PATH", "volume: DICOM folder or file, NIfTI (.nii, .nii.gz) or MetaImage (.mha, .mhd)",
               [](RenderJob& j, const std::string& v) {
                 j.scene.volume_path = v;
                 j.scene.demo = false;
                 return std::string();
               }});
  s.push_back({"--series", "series_uid", "UID", "DICOM series of the --volume folder (see rvx series)",
               [](RenderJob& j, const std::string& v) {
                 if (v.empty()) return std::string("expected a SeriesInstanceUID");
                 j.scene.series_uid = v;
                 return std::string();
               }});
  s.push_back({"--strict-spacing", "strict_spacing", nullptr,
               "refuse DICOM series whose slice spacing varies (default: resample them onto an even grid, with a note)",
               [](RenderJob& j, const std::string&) {
                 j.scene.strict_spacing = true;
                 return std::string();
               }});
  s.push_back({"--mesh", "meshes.path", "PATH", "add a mesh (OFF, OBJ, STL, PLY) in patient mm; repeatable",
               [](RenderJob& j, const std::string& v) {
                 j.scene.demo = false;
                 j.scene.meshes.push_back({v, std::nullopt, std::nullopt, {}});
                 return std::string();
               }});
  s.push_back({"--mesh-color", "meshes.color", "#RRGGBB", "colour of the --mesh before it",
               [](RenderJob& j, const std::string& v) {
                 if (j.scene.meshes.empty()) return std::string("must follow a --mesh");
                 auto c = parse_hex_color(v);
                 if (!c) return "expected #RRGGBB, got '" + v + "'";
                 j.scene.meshes.back().color = *c;
                 return std::string();
               }});
  s.push_back({"--mesh-transform", "meshes.transform", "t=x,y,z;r=rx,ry,rz;s=k|FILE",
               "place the --mesh before it: scale, rotate (deg, x then y then z), translate (mm); "
               "or a file with a 4x4 matrix",
               [](RenderJob& j, const std::string& v) {
                 if (j.scene.meshes.empty()) return std::string("must follow a --mesh");
                 if (v.empty()) return std::string("expected a placement");
                 j.scene.meshes.back().transform = v;
                 return std::string();
               }});
  s.push_back({"--mesh-opacity", "meshes.opacity", "A", "opacity 0..1 of the --mesh before it",
               [](RenderJob& j, const std::string& v) {
                 if (j.scene.meshes.empty()) return std::string("must follow a --mesh");
                 double a = 1.0;
                 if (auto why = set_number(a, v, 0.0, 1.0, "an opacity"); !why.empty()) return why;
                 j.scene.meshes.back().opacity = float(a);
                 return std::string();
               }});
  s.push_back({"--tf", "transfer_function_path", "PRESET|FILE.json",
               "classification table: a preset (ct-bone, ct-soft-tissue, ct-skin, ct-lung, ct-vessels, "
               "mr-brain, mr-skin) or a JSON file",
               [](RenderJob& j, const std::string& v) {
                 j.scene.transfer_function_path = v;
                 return std::string();
               }});
  s.push_back({"--window", "window", "W", "window width: stretch the table's range onto [L-W/2, L+W/2] "
               "(no --tf: greyscale ramp)",
               [](RenderJob& j, const std::string& v) {
                 double w = 0.0;
                 if (auto why = set_number(w, v, 1e-6, 1e7, "a window width"); !why.empty()) return why;
                 j.scene.window = w;
                 return std::string();
               }});
  s.push_back({"--level", "level", "L", "window centre (level), in the volume's units (HU for CT)",
               [](RenderJob& j, const std::string& v) {
                 double l = 0.0;
                 if (auto why = set_number(l, v, -1e7, 1e7, "a level"); !why.empty()) return why;
                 j.scene.level = l;
                 return std::string();
               }});
  s.push_back({"--labels", "labels_path", "PATH", "label volume (NIfTI) segmenting --volume; resampled onto its grid",
               [](RenderJob& j, const std::string& v) {
                 j.scene.labels_path = v;
                 return std::string();
               }});
  s.push_back({"--label-table", "label_table_path", "FILE", "labels' names, colours, visibility: JSON, or mricron .txt/.lut",
               [](RenderJob& j, const std::string& v) {
                 j.scene.label_table_path = v;
                 return std::string();
               }});
  s.push_back({"--rtplan", "rtplan_path", "FILE", "RT Plan (DICOM RTPLAN): show its beams; see docs/radiotherapy.md",
               [](RenderJob& j, const std::string& v) {
                 j.scene.radiotherapy.rtplan_path = v;
                 return std::string();
               }});
  s.push_back({"--beam-filter", "beam_filter", "NAMES", "beams of the --rtplan to show: names or numbers, comma separated",
               [](RenderJob& j, const std::string& v) {
                 if (v.empty()) return std::string("expected beam names or numbers");
                 j.scene.radiotherapy.beam_filter = v;
                 return std::string();
               }});
  s.push_back({"--arc", "arc", nullptr, "dynamic beams (arcs, sliding MLC) swept through all their control points "
               "(default: the first)",
               [](RenderJob& j, const std::string&) {
                 j.scene.radiotherapy.arc = true;
                 return std::string();
               }});
  s.push_back({"--beam", "beams", "gantry=G,collimator=C,couch=T,iso=x,y,z,jaws=x1,x2,y1,y2[,sad=S][,color=#RRGGBB][,name=N]",
               "add a beam by its IEC 61217 numbers (deg, mm; also position=HFS.., surface=on|off, "
               "highlight=on|off, opacity=A, tint=S); repeatable",
               [](RenderJob& j, const std::string& v) {
                 auto beam = parse_beam_spec(v, int(j.scene.radiotherapy.beams.size()) + 1);
                 if (!beam) return beam.error();
                 j.scene.radiotherapy.beams.push_back(std::move(beam.value()));
                 return std::string();
               }});
  s.push_back({"--beam-style", "beam_styles", "[BEAM:]color=#RRGGBB,surface=on|off,opacity=A,highlight=on|off,tint=S",
               "how beams are drawn (default: green, surface opacity 0.25, anatomy inside tinted 0.35); "
               "BEAM: only that beam; repeatable",
               [](RenderJob& j, const std::string& v) {
                 auto style = parse_beam_style(v);
                 if (!style) return style.error();
                 j.scene.radiotherapy.beam_styles.push_back(std::move(style.value()));
                 return std::string();
               }});
  s.push_back({"--sphere", "spheres", "center=x,y,z,radius=r[,color=#RRGGBB][,opacity=a]",
               "add a spherical target (mm, default red, opacity 0.6); repeatable",
               [](RenderJob& j, const std::string& v) {
                 auto sphere = parse_sphere_spec(v);
                 if (!sphere) return sphere.error();
                 j.scene.radiotherapy.spheres.push_back(sphere.value());
                 return std::string();
               }});
  s.push_back({"--rtstruct", "rtstruct_path", "FILE", "RT Structure Set (DICOM RTSTRUCT): its ROIs as labels on the "
               "--volume's grid",
               [](RenderJob& j, const std::string& v) {
                 j.scene.radiotherapy.rtstruct_path = v;
                 return std::string();
               }});
  s.push_back({"--rtstruct-surfaces", "rtstruct_surfaces", nullptr, "draw the --rtstruct ROIs as smooth translucent "
               "surfaces instead of labels",
               [](RenderJob& j, const std::string&) {
                 j.scene.radiotherapy.rtstruct_surfaces = true;
                 return std::string();
               }});
  s.push_back({"--roi", "roi_filter", "NAMES", "ROIs of the --rtstruct to draw: names or numbers, comma separated "
               "(default: all with contours but EXTERNAL)",
               [](RenderJob& j, const std::string& v) {
                 if (v.empty()) return std::string("expected ROI names or numbers");
                 j.scene.radiotherapy.roi_filter = v;
                 return std::string();
               }});
  s.push_back({"--background", "background", "#RRGGBB", "background colour (default #000000)",
               [](RenderJob& j, const std::string& v) {
                 auto c = parse_hex_color(v);
                 if (!c) return "expected #RRGGBB, got '" + v + "'";
                 j.scene.background = *c;
                 return std::string();
               }});
  mark(s, marked, OptionGroup::scene);
  s.push_back({"--size", "camera.size", "WxH", "image size in pixels (default 512x512)",
               [](RenderJob& j, const std::string& v) {
                 const auto size = parse_size(v, 16384);
                 if (!size) return "expected WxH with 1..16384 pixels per side, got '" + v + "'";
                 j.camera.width = size->x;
                 j.camera.height = size->y;
                 return std::string();
               }});
  s.push_back({"--azimuth", "azimuth_deg", "DEG", "turn about the patient's superior axis (0: anterior view)",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.camera.azimuth_deg, v, -3600.0, 3600.0, "degrees");
               }});
  s.push_back({"--elevation", "elevation_deg", "DEG", "raise the camera toward superior",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.camera.elevation_deg, v, -90.0, 90.0, "degrees");
               }});
  s.push_back({"--zoom", "zoom", "F", "magnification (1: the scene fills the image)",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.camera.zoom, v, 1e-3, 1e3, "a zoom factor");
               }});
  s.push_back({"--projection", "projection", "parallel|perspective", "projection (default parallel)",
               [](RenderJob& j, const std::string& v) {
                 return set_choice(j.camera.projection, v,
                                   {{"parallel", Projection::parallel}, {"perspective", Projection::perspective}});
               }});
  s.push_back({"--fov", "fov_deg", "DEG", "perspective field of view (default 30)",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.camera.fov_deg, v, 0.5, 179.0, "degrees");
               }});
  s.push_back({"--pan", "pan_mm", "X,Y", "shift the scene across the image by X mm right and Y mm up",
               [](RenderJob& j, const std::string& v) {
                 const auto comma = v.find(',');
                 const auto x = comma == std::string::npos ? std::nullopt : parse_number(v.substr(0, comma));
                 const auto y = comma == std::string::npos ? std::nullopt : parse_number(v.substr(comma + 1));
                 if (!x || !y || std::abs(*x) > 1e6 || std::abs(*y) > 1e6) return "expected X,Y in mm, got '" + v + "'";
                 j.camera.pan_mm = {*x, *y};
                 return std::string();
               }});
  mark(s, marked, OptionGroup::camera);
  s.push_back({"--method", "method", "brute|rects|grid", "surface intersection method (default grid)",
               [](RenderJob& j, const std::string& v) {
                 return set_choice(j.settings.method, v,
                                   {{"brute", SurfaceMethod::brute}, {"rects", SurfaceMethod::rects},
                                    {"grid", SurfaceMethod::grid}});
               }});
  s.push_back({"--intersect", "intersect", "badouel|watertight",
               "ray-triangle test (default badouel, as the seed paper; watertight: Woop et al. 2013)",
               [](RenderJob& j, const std::string& v) {
                 return set_choice(j.settings.intersect, v,
                                   {{"badouel", IntersectTest::badouel}, {"watertight", IntersectTest::watertight}});
               }});
  s.push_back({"--cells", "cells", "N", "viewport cells for --method grid (default: a cost model over the mean rectangle size and the objects' projected area, viewport_grid.h)",
               [](RenderJob& j, const std::string& v) {
                 return set_count(j.settings.cells, v, 1, 16777216, "a positive cell count");
               }});
  s.push_back({"--step", "step_mm", "MM", "volume sample step (default: half the smallest voxel spacing, a quarter when the table has a band narrower than 10 % of its span)",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.settings.step_mm, v, 1e-3, 100.0, "a step in mm");
               }});
  s.push_back({"--ert", "ert_threshold", "THRESHOLD", "early ray termination opacity (default 0.99; 1 switches it off)",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.settings.ert_threshold, v, 0.01, 1.0, "an opacity");
               }});
  s.push_back({"--no-opacity-correction", "opacity_correction", nullptr, "composite split samples whole (for comparison)",
               [](RenderJob& j, const std::string&) {
                 j.settings.opacity_correction = false;
                 return std::string();
               }});
  s.push_back({"--no-ess", "empty_space_skipping", nullptr, "no empty-space skipping (same image, slower; for comparison)",
               [](RenderJob& j, const std::string&) {
                 j.settings.empty_space_skipping = false;
                 return std::string();
               }});
  s.push_back({"--classify", "classify", "auto|point|preintegrated|adaptive",
               "segment classification (default auto: adaptive at 1 voxel for a table with a narrow band, else point): one sample at the midpoint, pre-integrated between the "
               "samples at both ends (catches thin shells and narrow table bands), or adaptive: point "
               "samples, sampled finer between neighbours on different pieces of the table or whose opacities differ",
               [](RenderJob& j, const std::string& v) {
                 return set_choice(j.settings.classify, v,
                                   {{"auto", SegmentClassification::automatic},
                                    {"point", SegmentClassification::point},
                                    {"preintegrated", SegmentClassification::preintegrated},
                                    {"adaptive", SegmentClassification::adaptive}});
               }});
  s.push_back({"--jitter", "jitter", nullptr,
               "per-pixel phase of the sampling start (deterministic; default): no contour rings, fine noise instead",
               [](RenderJob& j, const std::string&) {
                 j.settings.jitter = true;
                 return std::string();
               }});
  s.push_back({"--no-jitter", "jitter", nullptr, "the same sampling phase for every pixel (contour rings on iso-surfaces)",
               [](RenderJob& j, const std::string&) {
                 j.settings.jitter = false;
                 return std::string();
               }});
  s.push_back({"--shading", "shading", nullptr, "Phong lighting: volume gradient normals, mesh face normals "
               "(default: flat)",
               [](RenderJob& j, const std::string&) {
                 j.settings.shading = true;
                 return std::string();
               }});
  s.push_back({"--refine", "refine_px", "off|2|4",
               "image-space adaptive refinement (default off): cast the corners of 2x2 or 4x4 pixel blocks first and "
               "fill a block bilinearly where its corners agree within --refine-tolerance, hit the volume alike and meet "
               "the same faces (4: undecided blocks split into 2x2); faster, loses features narrower than a block",
               [](RenderJob& j, const std::string& v) {
                 return set_choice(j.settings.refine_px, v, {{"off", 0}, {"2", 2}, {"4", 4}});
               }});
  s.push_back({"--refine-tolerance", "refine_tolerance_levels", "L",
               "with --refine: the largest difference of a colour or alpha channel between a block's corners, in 8-bit "
               "levels, that still lets the block be interpolated (default 3)",
               [](RenderJob& j, const std::string& v) {
                 return set_number(j.settings.refine_tolerance_levels, v, 0.0, 255.0, "8-bit levels");
               }});
  s.push_back({"--threads", "threads", "N", "worker threads (default: all cores)",
               [](RenderJob& j, const std::string& v) {
                 return set_count(j.settings.threads, v, 1, 1024, "a positive thread count");
               }});
  mark(s, marked, OptionGroup::rendering);
  s.push_back({"--stats", "stats_path", "FILE.json", "write the frame's counts and times as JSON",
               [](RenderJob& j, const std::string& v) {
                 j.stats_path = v;
                 return std::string();
               }});
  s.push_back({"--repeat", "repeat", "N",
               "render the frame N times in one process (default 1); --stats then adds first_frame_ms, "
               "warm_median_ms, warm_min_ms, warm_median_cpu_ms (process CPU time); the image is the first frame's",
               [](RenderJob& j, const std::string& v) {
                 return set_count(j.repeat, v, 1, 100000, "a frame count 1..100000");
               }});
  s.push_back({"--turn", "turn_deg", "DEG", "with --repeat: turn the view by DEG of azimuth from frame to frame (default 0)",
               [](RenderJob& j, const std::string& v) { return set_number(j.turn_deg, v, -360.0, 360.0, "degrees"); }});
  s.push_back({"-o", "output_path", "OUT.png|OUT.dcm",
               "output image: PNG, or a DICOM Secondary Capture in the source's study (.dcm)",
               [](RenderJob& j, const std::string& v) {
                 j.output_path = v;
                 return std::string();
               }});
  s.push_back({"--save-scene", "save_scene_path", "FILE.rvxscene", "write the scene the options describe as a scene file",
               [](RenderJob& j, const std::string& v) {
                 if (v.empty()) return std::string("expected a file name");
                 j.save_scene_path = v;
                 return std::string();
               }});
  s.push_back({"--screenshot", "screenshot_path", "OUT.png",
               "save the view's full-resolution frame at the scene's viewport size and quit",
               [](RenderJob& j, const std::string& v) {
                 if (v.empty()) return std::string("expected a file name");
                 j.screenshot_path = v;
                 return std::string();
               }, OptionGroup::outputs, OptionScope::application});
  s.push_back({"--window-shot", "window_shot_path", "OUT.png", "save the whole window, panels included, and quit",
               [](RenderJob& j, const std::string& v) {
                 if (v.empty()) return std::string("expected a file name");
                 j.window_shot_path = v;
                 return std::string();
               }, OptionGroup::outputs, OptionScope::application});
  mark(s, marked, OptionGroup::outputs);
  return s;
}

}  // namespace

const std::vector<OptionSpec>& render_option_specs() {
  static const std::vector<OptionSpec> specs = make_specs();
  return specs;
}

Result<RenderJob> parse_render_args(const std::vector<std::string>& args, OptionScope scope,
                                    const RenderJob* over_scene) {
  RenderJob job;
  job.scene.demo = true;  // no scene arguments: the embedded demo
  if (over_scene) job = *over_scene;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const OptionSpec* spec = find_option(arg);
    if (!spec || (spec->scope == OptionScope::application && scope != OptionScope::application))
      return Error{arg + ": unknown option (see --help)"};
    if (over_scene && spec->group == OptionGroup::scene && std::string(spec->name) != "--scene")
      return Error{arg + ": cannot be combined with --scene (the scene file says what to load; edit it, or "
                         "render without --scene)"};
    std::string value;
    if (spec->value) {
      if (i + 1 >= args.size()) return Error{arg + ": missing value " + spec->value};
      value = args[++i];
    }
    if (auto why = spec->apply(job, value); !why.empty()) return Error{arg + ": " + why};
  }
  return job;
}

const OptionSpec* find_option(const std::string& name) {
  for (const auto& s : render_option_specs())
    if (name == s.name) return &s;
  return nullptr;
}

const OptionSpec* option_for_field(const std::string& field) {
  for (const auto& s : render_option_specs())
    if (field == s.field) return &s;
  return nullptr;
}

std::string flag_message(const Error& error) {
  std::string text = error.message;
  if (const OptionSpec* spec = error.field.empty() ? nullptr : option_for_field(error.field)) {
    const std::string own = error.field + ": ";
    if (text.rfind(own, 0) == 0) text.erase(0, own.size());
    if (text.rfind(spec->name, 0) != 0) text = std::string(spec->name) + ": " + text;
  }
  // Other fields the message names, by their identifiers (with an underscore, which ordinary
  // words never have).
  const auto word_char = [&](std::size_t i) {
    return i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_' || text[i] == '.');
  };
  for (const auto& s : render_option_specs()) {
    const std::string f = s.field;
    if (f.find('_') == std::string::npos) continue;
    for (std::size_t at = text.find(f); at != std::string::npos; at = text.find(f, at)) {
      if ((at > 0 && word_char(at - 1)) || word_char(at + f.size())) {
        at += f.size();
        continue;
      }
      text.replace(at, f.size(), s.name);
      at += std::string(s.name).size();
    }
  }
  return text;
}

std::string render_options_usage(OptionScope scope) {
  std::ostringstream o;
  for (const auto& s : render_option_specs()) {
    if (s.scope == OptionScope::application && scope != OptionScope::application) continue;
    std::string left = std::string(s.name) + (s.value ? std::string(" ") + s.value : "");
    o << "  " << left;
    if (left.size() >= 34) o << "\n  " << std::string(34, ' ');  // long names: help on its own line
    for (std::size_t pad = left.size(); pad < 34; ++pad) o << ' ';
    o << s.help << "\n";
  }
  return o.str();
}

}  // namespace rvx
