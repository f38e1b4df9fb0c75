#include "io/rt_scene.h"

#include <cmath>
#include <sstream>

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

}  // namespace

Status add_radiotherapy(Scene& scene, const SceneRequest& request) {
  const std::string volume_for = scene.volume ? scene.volume->frame_of_reference_uid : std::string();

  for (std::size_t s = 0; s < request.spheres.size(); ++s) {
    const TargetSphere& t = request.spheres[s];
    const std::string who = "sphere " + std::to_string(s + 1);
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(t.center_mm[a])) return Error{who + ": centre is not finite"};
    if (!std::isfinite(t.radius_mm) || !(t.radius_mm > 0.0) || t.radius_mm > 1e4)
      return Error{who + ": radius must be a positive number of mm (up to 10 m)"};
    TriangleMesh m = make_sphere(t.center_mm, t.radius_mm, 24, 48);
    m.name = "target sphere " + std::to_string(s + 1);
    m.rgba = glm::vec4(t.color.value_or(glm::vec3(1.f, 0.19f, 0.19f)), t.opacity.value_or(0.6f));
    if (auto why = m.validate(/*geometry=*/false); !why.empty()) return Error{who + ": " + why};
    scene.meshes.push_back(std::move(m));
  }

  if (!request.rtstruct_path.empty()) {
    const std::string& path = request.rtstruct_path;
    if (!scene.volume) return Error{path + ": structures are drawn on a volume's grid; there is no volume"};
    auto set = read_rt_struct(path);
    if (!set) return Error{set.error()};
    auto rois = select_rois(*set, request.roi_filter, path);
    if (!rois) return Error{rois.error()};
    for (const Roi& roi : *rois)
      if (!roi.frame_of_reference_uid.empty() && !volume_for.empty() && roi.frame_of_reference_uid != volume_for)
        return Error{mismatch(path, "ROI '" + roi.name + "'", roi.frame_of_reference_uid, volume_for)};
    if (request.rtstruct_surfaces) {
      return Error{path + ": ROI surfaces are not available in this build"};
    } else {
      if (scene.labels)
        return Error{path + ": the volume has a label volume already; draw the structures as surfaces instead"};
      auto labels = rasterize_rois(*rois, scene.volume->geometry);
      if (!labels) return Error{path + ": " + labels.error()};
      scene.labels = std::move(labels.value());
    }
  }

  const std::size_t first_new = scene.beams.size();
  if (!request.rtplan_path.empty()) {
    auto plan = read_rt_plan(request.rtplan_path, scene.volume ? scene.volume->patient_position : std::string());
    if (!plan) return Error{plan.error()};
    if (!plan->frame_of_reference_uid.empty() && !volume_for.empty() && plan->frame_of_reference_uid != volume_for)
      return Error{mismatch(plan->path, "the plan", plan->frame_of_reference_uid, volume_for)};
    if (!request.beam_filter.empty())
      if (auto st = filter_beams(*plan, request.beam_filter); !st) return Error{st.error()};
    for (Beam& b : plan->beams) {
      b.arc = request.arc && b.type == "DYNAMIC";
      apply(request.beam_style, b);
      if (auto why = b.validate(); !why.empty()) return Error{plan->path + ": " + beam_name(b) + ": " + why};
      scene.beams.push_back(std::move(b));
    }
  }
  for (const ManualBeam& m : request.beams) {
    Beam b = m.beam;
    apply(request.beam_style, b);
    apply(m.style, b);
    if (auto why = b.validate(); !why.empty()) return Error{beam_name(b) + ": " + why};
    scene.beams.push_back(std::move(b));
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
          why << (beam.plan_label.empty() ? "" : request.rtplan_path + ": ") << beam_name(beam) << ": isocentre ("
              << p.x << ", " << p.y << ", " << p.z << ") mm lies " << d << " mm outside the volume and meshes";
          return Error{why.str()};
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
      return Error{(beam.plan_label.empty() ? "" : request.rtplan_path + ": ") + beam_name(beam) +
                   ": the beam does not reach the volume"};
  }
  return Ok{};
}

}  // namespace rvx
