#include "scene/scene_description.h"

#include <cmath>
#include <sstream>

namespace rvx {

std::string ClassificationChoice::display_name() const {
  std::string name = source.empty() ? "automatic" : source;
  if (const auto slash = name.find_last_of('/'); slash != std::string::npos) name = name.substr(slash + 1);
  return edited ? name + " (edited)" : name;
}

std::string SceneDescription::validate() const {
  if (auto why = camera.validate()) return why->message;
  if (classification.table)
    if (auto why = classification.table->validate(); !why.empty()) return "classification: " + why;
  if (classification.window && !(*classification.window > 0.0 && std::isfinite(*classification.window)))
    return "classification.window: must be a positive number";
  if (classification.level && !std::isfinite(*classification.level)) return "classification.level: must be finite";
  if (labels.table) {
    if (labels.path.empty()) return "labels.table: needs a label volume (labels.path)";
    if (auto why = labels.table->validate(); !why.empty()) return "labels.table: " + why;
  }
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const SceneObject& o = objects[i];
    const std::string at = "objects[" + std::to_string(i) + "]";
    if (o.shape == SceneObject::Shape::file && o.path.empty()) return at + ".path: missing";
    if (o.shape == SceneObject::Shape::sphere && !(o.radius_mm > 0.0 && std::isfinite(o.radius_mm)))
      return at + ".radius_mm: must be a positive number";
    if (o.shape == SceneObject::Shape::demo && (!demo || o.demo_index < 0))
      return at + ".demo: a demo mesh needs the demo scene";
    if (o.color)
      for (int c = 0; c < 3; ++c)
        if (!((*o.color)[c] >= 0.f && (*o.color)[c] <= 1.f)) return at + ".color: components must lie in 0..1";
    if (o.opacity && !(*o.opacity >= 0.f && *o.opacity <= 1.f)) return at + ".opacity: must lie in 0..1";
    if (auto why = o.placement.validate(); !why.empty()) return at + ": " + why;
  }
  for (int c = 0; c < 3; ++c)
    if (!(background[c] >= 0.f && background[c] <= 1.f)) return "background: components must lie in 0..1";
  if (!(render.step_mm >= 0.0 && std::isfinite(render.step_mm))) return "render.step_mm: must not be negative";
  if (!(render.ert_threshold > 0.0 && render.ert_threshold <= 1.0)) return "render.ert_threshold: must lie in (0, 1]";
  if (render.cells < 0) return "render.cells: must not be negative";
  return {};
}

std::string rendering_summary(const SceneDescription& d) {
  std::ostringstream o;
  o << "RenderVox hybrid volume and surface ray casting";
  if (!d.volume_path.empty()) {
    std::string name = d.volume_path;
    while (name.size() > 1 && name.back() == '/') name.pop_back();
    if (const auto slash = name.find_last_of('/'); slash != std::string::npos) name = name.substr(slash + 1);
    o << "; volume " << name;
    if (!d.series_uid.empty()) o << " series " << d.series_uid;
  } else if (d.demo) {
    o << "; demo phantom";
  }
  o << "; classification " << d.classification.display_name();
  std::size_t shown = 0;
  for (const auto& ob : d.objects) shown += ob.visible ? 1 : 0;
  if (shown) o << "; " << shown << (shown == 1 ? " object" : " objects");
  o << "; " << (d.camera.projection == Projection::parallel ? "parallel" : "perspective") << " projection, azimuth "
    << d.camera.azimuth_deg << ", elevation " << d.camera.elevation_deg << " deg";
  return o.str();
}

TriangleMesh make_sphere_object(double radius_mm) {
  // 24 x 48: facets under 1 % of the radius off the sphere, 2,208 faces.
  return make_sphere(glm::dvec3(0.0), radius_mm, 24, 48);
}

void apply_tables(const SceneDescription& d, Scene& scene) {
  if (d.classification.table) scene.transfer_function = *d.classification.table;
  if (scene.labels && d.labels.table) scene.labels->table = *d.labels.table;
  scene.background = d.background;
}

std::vector<TriangleMesh> place_objects(const SceneDescription& d, const std::vector<const TriangleMesh*>& geometry) {
  std::vector<TriangleMesh> meshes;
  for (std::size_t i = 0; i < d.objects.size() && i < geometry.size(); ++i) {
    const SceneObject& o = d.objects[i];
    if (!o.visible || !geometry[i]) continue;
    TriangleMesh mesh = *geometry[i];
    if (!o.name.empty()) mesh.name = o.name;
    if (o.color) {
      mesh.rgba.r = o.color->r;
      mesh.rgba.g = o.color->g;
      mesh.rgba.b = o.color->b;
    }
    if (o.opacity) mesh.rgba.a = *o.opacity;
    // The placement moves the mesh from where its source put it (a demo mesh's own placement).
    const glm::dmat4 placed = o.placement.matrix();
    mesh.transform = mesh.transform == glm::dmat4(1.0) ? placed : placed * mesh.transform;
    meshes.push_back(std::move(mesh));
  }
  return meshes;
}

void compose_scene(const SceneDescription& d, const std::vector<TriangleMesh>& geometry, Scene& scene) {
  std::vector<const TriangleMesh*> pointers;
  for (const auto& g : geometry) pointers.push_back(&g);
  apply_tables(d, scene);
  scene.meshes = place_objects(d, pointers);
}

}  // namespace rvx
