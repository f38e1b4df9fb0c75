#include "io/scene_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include "io/atomic_file.h"
#include "io/json_document.h"
#include "io/label_table_io.h"
#include "io/transfer_function_io.h"

namespace rvx {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kFormat = "rendervox-scene";

// A problem found while reading: where (the key path) and what.
struct Problem {
  std::string what;
};

std::string join(const std::string& at, const std::string& key) { return at.empty() ? key : at + "." + key; }

void expect_object(const json& j, const std::string& at) {
  if (!j.is_object()) throw Problem{at + ": expected an object"};
}

void check_keys(const json& j, const std::string& at, std::initializer_list<const char*> allowed) {
  expect_object(j, at);
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* k) { return it.key() == k; }))
      throw Problem{join(at, it.key()) + ": unknown key"};
}

double number(const json& j, const std::string& at) {
  if (!j.is_number()) throw Problem{at + ": expected a number"};
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw Problem{at + ": expected a finite number"};
  return v;
}

int integer(const json& j, const std::string& at) {
  const double v = number(j, at);
  if (v != std::floor(v) || std::abs(v) > 1e9) throw Problem{at + ": expected an integer"};
  return int(v);
}

bool boolean(const json& j, const std::string& at) {
  if (!j.is_boolean()) throw Problem{at + ": expected true or false"};
  return j.get<bool>();
}

std::string string(const json& j, const std::string& at) {
  if (!j.is_string()) throw Problem{at + ": expected a string"};
  return j.get<std::string>();
}

template <int N>
glm::vec<N, double> vector(const json& j, const std::string& at) {
  if (!j.is_array() || j.size() != std::size_t(N)) throw Problem{at + ": expected " + std::to_string(N) + " numbers"};
  glm::vec<N, double> v;
  for (int i = 0; i < N; ++i) v[i] = number(j[std::size_t(i)], at + "[" + std::to_string(i) + "]");
  return v;
}

glm::vec3 unit_colour(const json& j, const std::string& at) {
  const glm::dvec3 c = vector<3>(j, at);
  for (int i = 0; i < 3; ++i)
    if (c[i] < 0.0 || c[i] > 1.0) throw Problem{at + ": components must lie in 0..1"};
  return glm::vec3(c);
}

// A path in the file, taken against the scene file's folder when relative.
std::string path_from_file(const json& j, const std::string& at, const std::string& folder) {
  const std::string p = string(j, at);
  if (p.empty()) throw Problem{at + ": empty path"};
  const fs::path path(p);
  return path.is_absolute() || folder.empty() ? p : (fs::path(folder) / path).lexically_normal().string();
}

// A path as the file stores it: relative when the data lie inside the scene file's folder.
std::string path_for_file(const std::string& p, const std::string& folder) {
  if (folder.empty()) return p;
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec).lexically_normal();
  const fs::path dir = fs::absolute(folder, ec).lexically_normal();
  if (ec) return p;
  const fs::path rel = abs.lexically_relative(dir);
  if (rel.empty() || *rel.begin() == "..") return abs.string();
  return rel.string();
}

bool is_preset(const std::string& name) {
  const auto& names = preset_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

void check_table_keys(const json& t, const std::string& at) {
  check_keys(t, at, {"opacity_unit_distance_mm", "points", "color", "opacity"});
  auto each = [&](const char* list, std::initializer_list<const char*> keys) {
    if (!t.contains(list)) return;
    if (!t[list].is_array()) throw Problem{join(at, list) + ": expected an array"};
    for (std::size_t i = 0; i < t[list].size(); ++i)
      check_keys(t[list][i], join(at, list) + "[" + std::to_string(i) + "]", keys);
  };
  each("points", {"value", "rgba"});
  each("color", {"value", "rgb"});
  each("opacity", {"value", "alpha"});
}

TransferFunction table_from(const json& t, const std::string& at, const std::string& origin) {
  check_table_keys(t, at);
  auto tf = parse_transfer_function(t.dump(), origin + ": " + at);
  if (!tf) throw Problem{tf.error().substr(origin.size() + 2)};
  return tf.value();
}

LabelTable label_table_from(const json& t, const std::string& at, const std::string& origin) {
  check_keys(t, at, {"opacity_unit_distance_mm", "labels"});
  if (t.contains("labels") && t["labels"].is_array())
    for (std::size_t i = 0; i < t["labels"].size(); ++i) {
      const std::string li = join(at, "labels") + "[" + std::to_string(i) + "]";
      const json& l = t["labels"][i];
      check_keys(l, li, {"value", "name", "rgba", "visible", "tf"});
      if (l.contains("tf") && l["tf"].is_object()) check_table_keys(l["tf"], join(li, "tf"));
    }
  auto table = parse_label_table_json(t.dump(), origin + ": " + at);
  if (!table) throw Problem{table.error().substr(origin.size() + 2)};
  return table.value();
}

SceneObject object_from(const json& j, const std::string& at, const std::string& folder) {
  check_keys(j, at, {"name", "mesh", "sphere", "demo_mesh", "color", "opacity", "visible", "translate_mm",
                     "rotate_deg", "scale", "matrix"});
  SceneObject o;
  const int shapes = int(j.contains("mesh")) + int(j.contains("sphere")) + int(j.contains("demo_mesh"));
  if (shapes != 1) throw Problem{at + ": needs exactly one of \"mesh\" (a file), \"sphere\", \"demo_mesh\""};
  if (j.contains("mesh")) {
    o.shape = SceneObject::Shape::file;
    o.path = path_from_file(j["mesh"], join(at, "mesh"), folder);
  } else if (j.contains("sphere")) {
    o.shape = SceneObject::Shape::sphere;
    check_keys(j["sphere"], join(at, "sphere"), {"radius_mm"});
    if (!j["sphere"].contains("radius_mm")) throw Problem{join(at, "sphere.radius_mm") + ": missing"};
    o.radius_mm = number(j["sphere"]["radius_mm"], join(at, "sphere.radius_mm"));
    if (!(o.radius_mm > 0.0)) throw Problem{join(at, "sphere.radius_mm") + ": must be positive"};
  } else {
    o.shape = SceneObject::Shape::demo;
    o.demo_index = integer(j["demo_mesh"], join(at, "demo_mesh"));
  }
  if (j.contains("name")) o.name = string(j["name"], join(at, "name"));
  if (j.contains("color")) o.color = unit_colour(j["color"], join(at, "color"));
  if (j.contains("opacity")) {
    const double a = number(j["opacity"], join(at, "opacity"));
    if (a < 0.0 || a > 1.0) throw Problem{join(at, "opacity") + ": must lie in 0..1"};
    o.opacity = float(a);
  }
  if (j.contains("visible")) o.visible = boolean(j["visible"], join(at, "visible"));
  if (j.contains("translate_mm")) o.placement.translate_mm = vector<3>(j["translate_mm"], join(at, "translate_mm"));
  if (j.contains("rotate_deg")) o.placement.rotate_deg = vector<3>(j["rotate_deg"], join(at, "rotate_deg"));
  if (j.contains("scale")) {
    if (j["scale"].is_number()) o.placement.scale = glm::dvec3(number(j["scale"], join(at, "scale")));
    else o.placement.scale = vector<3>(j["scale"], join(at, "scale"));
  }
  if (j.contains("matrix")) {
    const json& m = j["matrix"];
    const std::string mat = join(at, "matrix");
    if (!m.is_array() || m.size() != 16) throw Problem{mat + ": expected 16 numbers (4x4, row by row)"};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        o.placement.base[c][r] = number(m[std::size_t(4 * r + c)], mat + "[" + std::to_string(4 * r + c) + "]");
    if (std::abs(o.placement.base[0][3]) > 1e-9 || std::abs(o.placement.base[1][3]) > 1e-9 ||
        std::abs(o.placement.base[2][3]) > 1e-9 || std::abs(o.placement.base[3][3] - 1.0) > 1e-9)
      throw Problem{mat + ": not affine (last row must be 0 0 0 1)"};
  }
  if (auto why = o.placement.validate(); !why.empty()) throw Problem{at + ": " + why};
  return o;
}

float unit_number(const json& j, const std::string& at) {
  const double v = number(j, at);
  if (v < 0.0 || v > 1.0) throw Problem{at + ": must lie in 0..1"};
  return float(v);
}

BeamStyle style_from(const json& j, const std::string& at, std::initializer_list<const char*> extra = {}) {
  std::vector<const char*> keys{"color", "surface", "surface_opacity", "highlight", "tint_strength"};
  keys.insert(keys.end(), extra.begin(), extra.end());
  expect_object(j, at);
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return it.key() == k; }))
      throw Problem{join(at, it.key()) + ": unknown key"};
  BeamStyle s;
  if (j.contains("color")) s.color = unit_colour(j["color"], join(at, "color"));
  if (j.contains("surface")) s.surface = boolean(j["surface"], join(at, "surface"));
  if (j.contains("surface_opacity")) s.surface_opacity = unit_number(j["surface_opacity"], join(at, "surface_opacity"));
  if (j.contains("highlight")) s.highlight = boolean(j["highlight"], join(at, "highlight"));
  if (j.contains("tint_strength")) s.tint_strength = unit_number(j["tint_strength"], join(at, "tint_strength"));
  return s;
}

ManualBeam manual_beam_from(const json& j, const std::string& at) {
  check_keys(j, at, {"name", "number", "sad_mm", "gantry_deg", "collimator_deg", "couch_deg", "isocenter_mm",
                     "jaws_mm", "patient_position", "style"});
  for (const char* required : {"gantry_deg", "isocenter_mm", "jaws_mm"})
    if (!j.contains(required)) throw Problem{join(at, required) + ": missing"};
  ManualBeam m;
  Beam& b = m.beam;
  BeamControlPoint cp;
  if (j.contains("number")) b.number = integer(j["number"], join(at, "number"));
  b.name = j.contains("name") ? string(j["name"], join(at, "name")) : "beam " + std::to_string(b.number);
  if (j.contains("sad_mm")) b.sad_mm = number(j["sad_mm"], join(at, "sad_mm"));
  cp.gantry_deg = number(j["gantry_deg"], join(at, "gantry_deg"));
  if (j.contains("collimator_deg")) cp.collimator_deg = number(j["collimator_deg"], join(at, "collimator_deg"));
  if (j.contains("couch_deg")) cp.couch_deg = number(j["couch_deg"], join(at, "couch_deg"));
  cp.isocenter_mm = vector<3>(j["isocenter_mm"], join(at, "isocenter_mm"));
  const glm::dvec4 jaws = vector<4>(j["jaws_mm"], join(at, "jaws_mm"));
  cp.x1_mm = jaws[0];
  cp.x2_mm = jaws[1];
  cp.y1_mm = jaws[2];
  cp.y2_mm = jaws[3];
  if (j.contains("patient_position")) {
    const std::string code = string(j["patient_position"], join(at, "patient_position"));
    const auto p = parse_patient_position(code);
    if (!p) throw Problem{join(at, "patient_position") + ": expected HFS, HFP, FFS, FFP, HFDR, HFDL, FFDR or FFDL, got \"" + code + "\""};
    b.patient_position = *p;
  }
  b.control_points = {cp};
  if (j.contains("style")) m.style = style_from(j["style"], join(at, "style"));
  if (auto why = b.validate(); !why.empty()) throw Problem{at + ": " + why};
  return m;
}

RadiotherapyChoice radiotherapy_from(const json& r, const std::string& folder) {
  const std::string at = "radiotherapy";
  check_keys(r, at, {"rtplan", "beam_filter", "arc", "beams", "beam_styles", "spheres", "rtstruct", "roi_filter",
                     "rtstruct_surfaces"});
  RadiotherapyChoice rt;
  if (r.contains("rtplan")) rt.rtplan_path = path_from_file(r["rtplan"], join(at, "rtplan"), folder);
  if (r.contains("beam_filter")) rt.beam_filter = string(r["beam_filter"], join(at, "beam_filter"));
  if (r.contains("arc")) rt.arc = boolean(r["arc"], join(at, "arc"));
  auto each = [&](const char* key, const auto& read) {
    if (!r.contains(key)) return;
    if (!r[key].is_array()) throw Problem{join(at, key) + ": expected an array"};
    for (std::size_t i = 0; i < r[key].size(); ++i) read(r[key][i], join(at, key) + "[" + std::to_string(i) + "]");
  };
  each("beams", [&](const json& j, const std::string& ai) { rt.beams.push_back(manual_beam_from(j, ai)); });
  each("beam_styles", [&](const json& j, const std::string& ai) {
    const BeamStyle style = style_from(j, ai, {"beam"});
    rt.beam_styles.push_back({j.contains("beam") ? string(j["beam"], join(ai, "beam")) : std::string(), style});
  });
  each("spheres", [&](const json& j, const std::string& ai) {
    check_keys(j, ai, {"center_mm", "radius_mm", "color", "opacity"});
    for (const char* required : {"center_mm", "radius_mm"})
      if (!j.contains(required)) throw Problem{join(ai, required) + ": missing"};
    TargetSphere t;
    t.center_mm = vector<3>(j["center_mm"], join(ai, "center_mm"));
    t.radius_mm = number(j["radius_mm"], join(ai, "radius_mm"));
    if (!(t.radius_mm > 0.0)) throw Problem{join(ai, "radius_mm") + ": must be positive"};
    if (j.contains("color")) t.color = unit_colour(j["color"], join(ai, "color"));
    if (j.contains("opacity")) t.opacity = unit_number(j["opacity"], join(ai, "opacity"));
    rt.spheres.push_back(t);
  });
  if (r.contains("rtstruct")) rt.rtstruct_path = path_from_file(r["rtstruct"], join(at, "rtstruct"), folder);
  if (r.contains("roi_filter")) rt.roi_filter = string(r["roi_filter"], join(at, "roi_filter"));
  if (r.contains("rtstruct_surfaces")) rt.rtstruct_surfaces = boolean(r["rtstruct_surfaces"], join(at, "rtstruct_surfaces"));
  return rt;
}

SceneDescription description_from(const json& doc, const std::string& origin, const std::string& folder) {
  expect_object(doc, "scene");
  if (!doc.contains("format") || !doc["format"].is_string() || doc["format"].get<std::string>() != kFormat)
    throw Problem{std::string("not a RenderVox scene (\"format\" must be \"") + kFormat + "\")"};
  if (!doc.contains("version")) throw Problem{"version: missing"};
  const int version = integer(doc["version"], "version");
  if (version > kSceneFileVersion)
    throw Problem{"version " + std::to_string(version) + " is newer than this RenderVox reads (" +
                  std::to_string(kSceneFileVersion) + "); open it with a newer RenderVox"};
  if (version < 1) throw Problem{"version: must be 1 or more"};
  check_keys(doc, "", {"format", "version", "demo", "volume", "classification", "labels", "objects", "camera",
                       "viewport", "render", "background", "radiotherapy"});
  SceneDescription d;
  if (doc.contains("demo")) d.demo = boolean(doc["demo"], "demo");
  if (doc.contains("volume")) {
    const json& v = doc["volume"];
    check_keys(v, "volume", {"path", "series_uid", "strict_spacing"});
    if (!v.contains("path")) throw Problem{"volume.path: missing"};
    d.volume_path = path_from_file(v["path"], "volume.path", folder);
    if (v.contains("series_uid")) d.series_uid = string(v["series_uid"], "volume.series_uid");
    if (v.contains("strict_spacing")) d.strict_spacing = boolean(v["strict_spacing"], "volume.strict_spacing");
  }
  if (doc.contains("classification")) {
    const json& c = doc["classification"];
    check_keys(c, "classification", {"source", "window", "level", "table", "edited"});
    if (c.contains("source")) {
      d.classification.source = string(c["source"], "classification.source");
      if (!d.classification.source.empty() && !is_preset(d.classification.source))
        d.classification.source = path_from_file(c["source"], "classification.source", folder);
    }
    if (c.contains("window")) d.classification.window = number(c["window"], "classification.window");
    if (c.contains("level")) d.classification.level = number(c["level"], "classification.level");
    if (c.contains("table")) d.classification.table = table_from(c["table"], "classification.table", origin);
    if (c.contains("edited")) d.classification.edited = boolean(c["edited"], "classification.edited");
  }
  if (doc.contains("labels")) {
    const json& l = doc["labels"];
    check_keys(l, "labels", {"path", "table_path", "table"});
    if (!l.contains("path")) throw Problem{"labels.path: missing"};
    d.labels.path = path_from_file(l["path"], "labels.path", folder);
    if (l.contains("table_path")) d.labels.table_path = path_from_file(l["table_path"], "labels.table_path", folder);
    if (l.contains("table")) d.labels.table = label_table_from(l["table"], "labels.table", origin);
  }
  if (doc.contains("objects")) {
    if (!doc["objects"].is_array()) throw Problem{"objects: expected an array"};
    for (std::size_t i = 0; i < doc["objects"].size(); ++i)
      d.objects.push_back(object_from(doc["objects"][i], "objects[" + std::to_string(i) + "]", folder));
  }
  if (doc.contains("camera")) {
    const json& c = doc["camera"];
    check_keys(c, "camera", {"projection", "azimuth_deg", "elevation_deg", "zoom", "fov_deg", "pan_mm"});
    if (c.contains("projection")) {
      const std::string p = string(c["projection"], "camera.projection");
      if (p == "parallel") d.camera.projection = Projection::parallel;
      else if (p == "perspective") d.camera.projection = Projection::perspective;
      else throw Problem{"camera.projection: expected \"parallel\" or \"perspective\", got \"" + p + "\""};
    }
    if (c.contains("azimuth_deg")) d.camera.azimuth_deg = number(c["azimuth_deg"], "camera.azimuth_deg");
    if (c.contains("elevation_deg")) d.camera.elevation_deg = number(c["elevation_deg"], "camera.elevation_deg");
    if (c.contains("zoom")) d.camera.zoom = number(c["zoom"], "camera.zoom");
    if (c.contains("fov_deg")) d.camera.fov_deg = number(c["fov_deg"], "camera.fov_deg");
    if (c.contains("pan_mm")) d.camera.pan_mm = vector<2>(c["pan_mm"], "camera.pan_mm");
  }
  if (doc.contains("viewport")) {
    const json& v = doc["viewport"];
    check_keys(v, "viewport", {"width", "height"});
    if (v.contains("width")) d.camera.width = integer(v["width"], "viewport.width");
    if (v.contains("height")) d.camera.height = integer(v["height"], "viewport.height");
  }
  if (doc.contains("render")) {
    const json& r = doc["render"];
    check_keys(r, "render", {"method", "intersect", "cells", "step_mm", "ert_threshold", "opacity_correction",
                             "empty_space_skipping", "shading", "classify", "refine_px", "refine_tolerance_levels"});
    if (r.contains("method")) d.render.method = string(r["method"], "render.method");
    if (r.contains("intersect")) d.render.intersect = string(r["intersect"], "render.intersect");
    if (r.contains("cells")) d.render.cells = integer(r["cells"], "render.cells");
    if (r.contains("step_mm")) d.render.step_mm = number(r["step_mm"], "render.step_mm");
    if (r.contains("ert_threshold")) d.render.ert_threshold = number(r["ert_threshold"], "render.ert_threshold");
    if (r.contains("opacity_correction"))
      d.render.opacity_correction = boolean(r["opacity_correction"], "render.opacity_correction");
    if (r.contains("empty_space_skipping"))
      d.render.empty_space_skipping = boolean(r["empty_space_skipping"], "render.empty_space_skipping");
    if (r.contains("shading")) d.render.shading = boolean(r["shading"], "render.shading");
    if (r.contains("classify")) d.render.classify = string(r["classify"], "render.classify");
    if (r.contains("refine_px")) d.render.refine_px = integer(r["refine_px"], "render.refine_px");
    if (r.contains("refine_tolerance_levels"))
      d.render.refine_tolerance_levels = number(r["refine_tolerance_levels"], "render.refine_tolerance_levels");
  }
  if (doc.contains("background")) d.background = unit_colour(doc["background"], "background");
  if (doc.contains("radiotherapy")) d.radiotherapy = radiotherapy_from(doc["radiotherapy"], folder);
  if (auto why = d.validate(); !why.empty()) throw Problem{why};
  return d;
}

json vec_json(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

json style_json(const BeamStyle& s) {
  json j = json::object();
  if (s.color) j["color"] = {s.color->r, s.color->g, s.color->b};
  if (s.surface) j["surface"] = *s.surface;
  if (s.surface_opacity) j["surface_opacity"] = *s.surface_opacity;
  if (s.highlight) j["highlight"] = *s.highlight;
  if (s.tint_strength) j["tint_strength"] = *s.tint_strength;
  return j;
}

json radiotherapy_json(const RadiotherapyChoice& rt, const std::string& folder) {
  json r = json::object();
  if (!rt.rtplan_path.empty()) r["rtplan"] = path_for_file(rt.rtplan_path, folder);
  if (!rt.beam_filter.empty()) r["beam_filter"] = rt.beam_filter;
  if (rt.arc) r["arc"] = true;
  if (!rt.beams.empty()) {
    r["beams"] = json::array();
    for (const ManualBeam& m : rt.beams) {
      const Beam& b = m.beam;
      const BeamControlPoint& cp = b.control_points.front();
      json j = {{"name", b.name},
                {"number", b.number},
                {"sad_mm", b.sad_mm},
                {"gantry_deg", cp.gantry_deg},
                {"collimator_deg", cp.collimator_deg},
                {"couch_deg", cp.couch_deg},
                {"isocenter_mm", vec_json(cp.isocenter_mm)},
                {"jaws_mm", {cp.x1_mm, cp.x2_mm, cp.y1_mm, cp.y2_mm}},
                {"patient_position", to_string(b.patient_position)}};
      if (const json style = style_json(m.style); !style.empty()) j["style"] = style;
      r["beams"].push_back(j);
    }
  }
  if (!rt.beam_styles.empty()) {
    r["beam_styles"] = json::array();
    for (const auto& [who, style] : rt.beam_styles) {
      json j = style_json(style);
      if (!who.empty()) j["beam"] = who;
      r["beam_styles"].push_back(j);
    }
  }
  if (!rt.spheres.empty()) {
    r["spheres"] = json::array();
    for (const TargetSphere& t : rt.spheres) {
      json j = {{"center_mm", vec_json(t.center_mm)}, {"radius_mm", t.radius_mm}};
      if (t.color) j["color"] = {t.color->r, t.color->g, t.color->b};
      if (t.opacity) j["opacity"] = *t.opacity;
      r["spheres"].push_back(j);
    }
  }
  if (!rt.rtstruct_path.empty()) r["rtstruct"] = path_for_file(rt.rtstruct_path, folder);
  if (!rt.roi_filter.empty()) r["roi_filter"] = rt.roi_filter;
  if (rt.rtstruct_surfaces) r["rtstruct_surfaces"] = true;
  return r;
}

}  // namespace

Result<SceneDescription> parse_scene_json(const std::string& text, const std::string& origin, const std::string& folder) {
  auto doc = parse_json_object(text, origin);
  if (!doc) return Error{doc.error()};
  try {
    return description_from(*doc, origin, folder);
  } catch (const Problem& p) {
    return Error{origin + ": " + p.what};
  } catch (const json::exception& e) {
    return Error{origin + ": malformed scene (" + std::string(e.what()) + ")"};
  }
}

Result<SceneDescription> read_scene_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Error{path + ": scene file not found"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open scene file"};
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene_json(text.str(), path, fs::path(path).parent_path().string());
}

std::string scene_json(const SceneDescription& d, const std::string& folder) {
  json doc;
  doc["format"] = kFormat;
  doc["version"] = kSceneFileVersion;
  if (d.demo) doc["demo"] = true;
  if (!d.volume_path.empty()) {
    doc["volume"]["path"] = path_for_file(d.volume_path, folder);
    if (!d.series_uid.empty()) doc["volume"]["series_uid"] = d.series_uid;
    if (d.strict_spacing) doc["volume"]["strict_spacing"] = true;
  }
  json c = json::object();
  const auto& cls = d.classification;
  if (!cls.source.empty()) c["source"] = is_preset(cls.source) ? cls.source : path_for_file(cls.source, folder);
  if (cls.window) c["window"] = *cls.window;
  if (cls.level) c["level"] = *cls.level;
  if (cls.table) c["table"] = json::parse(transfer_function_json(*cls.table));
  if (cls.edited) c["edited"] = true;
  doc["classification"] = c;
  if (!d.labels.path.empty()) {
    doc["labels"]["path"] = path_for_file(d.labels.path, folder);
    if (!d.labels.table_path.empty()) doc["labels"]["table_path"] = path_for_file(d.labels.table_path, folder);
    if (d.labels.table) doc["labels"]["table"] = json::parse(label_table_json(*d.labels.table));
  }
  doc["objects"] = json::array();
  for (const auto& o : d.objects) {
    json j;
    if (!o.name.empty()) j["name"] = o.name;
    switch (o.shape) {
      case SceneObject::Shape::file: j["mesh"] = path_for_file(o.path, folder); break;
      case SceneObject::Shape::sphere: j["sphere"] = {{"radius_mm", o.radius_mm}}; break;
      case SceneObject::Shape::demo: j["demo_mesh"] = o.demo_index; break;
    }
    if (o.color) j["color"] = {o.color->r, o.color->g, o.color->b};
    if (o.opacity) j["opacity"] = *o.opacity;
    j["visible"] = o.visible;
    j["translate_mm"] = vec_json(o.placement.translate_mm);
    j["rotate_deg"] = vec_json(o.placement.rotate_deg);
    j["scale"] = vec_json(o.placement.scale);
    if (o.placement.base != glm::dmat4(1.0)) {
      json m = json::array();
      for (int r = 0; r < 4; ++r)
        for (int col = 0; col < 4; ++col) m.push_back(o.placement.base[col][r]);
      j["matrix"] = m;
    }
    doc["objects"].push_back(j);
  }
  const Camera& cam = d.camera;
  doc["camera"] = {{"projection", cam.projection == Projection::parallel ? "parallel" : "perspective"},
                   {"azimuth_deg", cam.azimuth_deg},
                   {"elevation_deg", cam.elevation_deg},
                   {"zoom", cam.zoom},
                   {"fov_deg", cam.fov_deg},
                   {"pan_mm", {cam.pan_mm.x, cam.pan_mm.y}}};
  doc["viewport"] = {{"width", cam.width}, {"height", cam.height}};
  const RenderChoices& r = d.render;
  doc["render"] = {{"method", r.method},
                   {"intersect", r.intersect},
                   {"cells", r.cells},
                   {"step_mm", r.step_mm},
                   {"ert_threshold", r.ert_threshold},
                   {"opacity_correction", r.opacity_correction},
                   {"empty_space_skipping", r.empty_space_skipping},
                   {"shading", r.shading},
                   {"classify", r.classify}};
  // Written only when on, so scene files without refinement stay as they were.
  if (r.refine_px != 0) {
    doc["render"]["refine_px"] = r.refine_px;
    doc["render"]["refine_tolerance_levels"] = r.refine_tolerance_levels;
  }
  doc["background"] = {d.background.r, d.background.g, d.background.b};
  if (!d.radiotherapy.empty()) doc["radiotherapy"] = radiotherapy_json(d.radiotherapy, folder);
  return doc.dump(2) + "\n";
}

Status write_scene_file(const std::string& path, const SceneDescription& description) {
  const std::string folder = fs::path(path).parent_path().string();
  return write_text_atomically(path, scene_json(description, folder.empty() ? "." : folder));
}

}  // namespace rvx
