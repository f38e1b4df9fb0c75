#include "io/rt_scene.h"

#include <cctype>
#include <cmath>
#include <limits>
#include <sstream>

#include "io/mask_surface.h"
#include "io/rt_plan.h"
#include "io/rt_struct.h"

namespace rvx {
namespace {

void apply(const BeamStyle& style, Beam& beam) {
  if (style.color) beam.color = *style.color;
  if (style.surface) beam.show_surface = *style.surface;
  if (style.surface_opacity) beam.surface_opacity = *style.surface_opacity;
  if (style.highlight) beam.highlight = *style.highlight;
  if (style.tint_strength) beam.tint_strength = *style.tint_strength;
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower((unsigned char)c));
  return s;
}

bool names(const std::string& who, const Beam& b) {
  return who.empty() || lower(who) == lower(b.name) || who == std::to_string(b.number);
}

std::string beam_name(const Beam& b) {
  return "beam " + std::to_string(b.number) + (b.name.empty() ? "" : " '" + b.name + "'");
}

// Distance from p to the box (0 inside).
double outside_by(const glm::dvec3& p, const SceneBox& box) {
  const glm::dvec3 d = glm::max(glm::max(box.lo - p, p - box.hi), glm::dvec3(0.0));
  return glm::length(d);
}

std::string mismatch(const std::string& path, const std::string& what, const std::string& theirs, const std::string& ours) {
  return path + ": " + what + " is in frame of reference " + theirs + ", the volume in " + ours +
         ": it belongs to another image set and would be misplaced";
}

// The ROI's surface: its voxels on the volume's grid (cropped to them, with a margin), meshed,
// smoothed against the voxel staircase and decimated.
Result<TriangleMesh> roi_surface(const Roi& roi, const VolumeGeometry& grid) {
  auto runs = rasterize_roi(roi, grid);
  if (!runs) return Error{runs.error()};
  if (runs->empty()) return Error{"ROI '" + roi.name + "' covers no voxel of the volume"};
  glm::ivec3 lo(std::numeric_limits<int>::max()), hi(std::numeric_limits<int>::min());
  for (const RoiRun& r : *runs) {
    lo = glm::min(lo, glm::ivec3(r.i0, r.j, r.k));
    hi = glm::max(hi, glm::ivec3(r.i1 - 1, r.j, r.k));
  }
  VolumeGeometry crop = grid;
  crop.dims = hi - lo + 1;
  crop.origin_mm = grid.index_to_world(glm::dvec3(lo));
  std::vector<std::uint8_t> inside(crop.voxel_count(), 0);
  for (const RoiRun& r : *runs)
    std::fill_n(inside.begin() + long(crop.linear_index(r.i0 - lo.x, r.j - lo.y, r.k - lo.z)), r.i1 - r.i0, 1);
  MaskSurfaceOptions options;
  options.smoothing_iterations = 10;
  options.max_faces = 20000;
  auto mesh = mask_surface(crop, inside, roi.name, options);
  if (!mesh) return Error{mesh.error()};
  mesh->rgba = glm::vec4(roi.color, roi.is_target() ? 0.6f : 0.3f);
  return mesh;
}

}  // namespace

Status add_radiotherapy(Scene& scene, const RadiotherapyChoice& rt) {
  const std::string volume_for = scene.volume ? scene.volume->frame_of_reference_uid : std::string();

  for (std::size_t s = 0; s < rt.spheres.size(); ++s) {
    const TargetSphere& t = rt.spheres[s];
    const std::string who = "sphere " + std::to_string(s + 1);
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(t.center_mm[a])) return Error{who + ": centre is not finite", "spheres"};
    if (!std::isfinite(t.radius_mm) || !(t.radius_mm > 0.0) || t.radius_mm > 1e4)
      return Error{who + ": radius must be a positive number of mm (up to 10 m)", "spheres"};
    TriangleMesh m = make_sphere(t.center_mm, t.radius_mm, 24, 48);
    m.name = "target sphere " + std::to_string(s + 1);
    m.rgba = glm::vec4(t.color.value_or(glm::vec3(1.f, 0.19f, 0.19f)), t.opacity.value_or(0.6f));
    if (auto why = m.validate(/*geometry=*/false); !why.empty()) return Error{who + ": " + why, "spheres"};
    scene.meshes.push_back(std::move(m));
  }

  if (!rt.rtstruct_path.empty()) {
    const std::string& path = rt.rtstruct_path;
    if (!scene.volume) return Error{path + ": structures are drawn on a volume's grid; there is none (volume_path)", "rtstruct_path"};
    auto set = read_rt_struct(path);
    if (!set) return Error{set.error(), "rtstruct_path"};
    if (!set->frame_of_reference_uid.empty() && !volume_for.empty() && set->frame_of_reference_uid != volume_for)
      return Error{mismatch(path, "the structure set", set->frame_of_reference_uid, volume_for), "rtstruct_path"};
    auto rois = select_rois(*set, rt.roi_filter, path);
    if (!rois) return Error{rois.error(), rt.roi_filter.empty() ? "rtstruct_path" : "roi_filter"};
    for (const Roi& roi : *rois)
      if (!roi.frame_of_reference_uid.empty() && !volume_for.empty() && roi.frame_of_reference_uid != volume_for)
        return Error{mismatch(path, "ROI '" + roi.name + "'", roi.frame_of_reference_uid, volume_for), "rtstruct_path"};
    if (rt.rtstruct_surfaces) {
      for (const Roi& roi : *rois) {
        auto mesh = roi_surface(roi, scene.volume->geometry);
        if (!mesh) return Error{path + ": " + mesh.error(), "rtstruct_path"};
        scene.meshes.push_back(std::move(mesh.value()));
      }
    } else {
      if (scene.labels)
        return Error{path + ": the volume has a label volume already (labels_path); draw the structures as surfaces (rtstruct_surfaces)", "rtstruct_path"};
      auto labels = rasterize_rois(*rois, scene.volume->geometry);
      if (!labels) return Error{path + ": " + labels.error(), "rtstruct_path"};
      scene.labels = std::move(labels.value());
    }
  }

  const std::size_t first_new = scene.beams.size();
  if (!rt.rtplan_path.empty()) {
    auto plan = read_rt_plan(rt.rtplan_path, scene.volume ? scene.volume->patient_position : std::string());
    if (!plan) return Error{plan.error(), "rtplan_path"};
    if (!plan->frame_of_reference_uid.empty() && !volume_for.empty() && plan->frame_of_reference_uid != volume_for)
      return Error{mismatch(plan->path, "the plan", plan->frame_of_reference_uid, volume_for), "rtplan_path"};
    if (!rt.beam_filter.empty())
      if (auto st = filter_beams(*plan, rt.beam_filter); !st) return Error{st.error(), "beam_filter"};
    for (Beam& b : plan->beams) {
      b.arc = rt.arc && b.type == "DYNAMIC";
      for (const auto& [who, style] : rt.beam_styles)
        if (names(who, b)) apply(style, b);
      if (auto why = b.validate(); !why.empty()) return Error{plan->path + ": " + beam_name(b) + ": " + why, "rtplan_path"};
      scene.beams.push_back(std::move(b));
    }
  }
  for (const ManualBeam& m : rt.beams) {
    Beam b = m.beam;
    for (const auto& [who, style] : rt.beam_styles)
      if (names(who, b)) apply(style, b);
    apply(m.style, b);
    if (auto why = b.validate(); !why.empty()) return Error{beam_name(b) + ": " + why, "beams"};
    scene.beams.push_back(std::move(b));
  }
  for (const auto& [who, style] : rt.beam_styles) {
    bool used = who.empty();
    for (std::size_t b = first_new; b < scene.beams.size(); ++b) used |= names(who, scene.beams[b]);
    if (!used) return Error{"beam_styles: no beam '" + who + "' to style", "beam_styles"};
  }
  if (scene.beams.size() == first_new) return Ok{};

  // Beams far from everything else are misplaced (a wrong unit or frame), not a view to draw.
  if (scene.volume || !scene.meshes.empty()) {
    const SceneBox box = beam_bounds(scene);  // the volume and meshes (beam surfaces come later)
    for (std::size_t b = first_new; b < scene.beams.size(); ++b) {
      const Beam& beam = scene.beams[b];
      for (std::size_t c = 0; c < beam.shown_control_points(); ++c) {
        const double d = outside_by(beam.control_points[c].isocenter_mm, box);
        if (d > kMaxIsocentreOutsideMm) {
          std::ostringstream why;
          const glm::dvec3 p = beam.control_points[c].isocenter_mm;
          why << (beam.plan_label.empty() ? "" : rt.rtplan_path + ": ") << beam_name(beam) << ": isocentre ("
              << p.x << ", " << p.y << ", " << p.z << ") mm lies " << d << " mm outside the volume and meshes";
          return Error{why.str(), beam.plan_label.empty() ? "beams" : "rtplan_path"};
        }
      }
    }
  }
  update_beam_surfaces(scene);
  for (std::size_t b = first_new; b < scene.beams.size(); ++b) {
    const Beam& beam = scene.beams[b];
    if (!beam.show_surface && !beam.highlight) continue;
    bool drawn = false;
    for (const auto& m : scene.meshes) drawn |= m.beam == int(b);
    if (!drawn)
      return Error{(beam.plan_label.empty() ? "" : rt.rtplan_path + ": ") + beam_name(beam) +
                   ": the beam does not reach the volume", beam.plan_label.empty() ? "beams" : "rtplan_path"};
  }
  return Ok{};
}

}  // namespace rvx
