#include "scene/scene.h"

#include <limits>

namespace rvx {

BoundingSphere Scene::bounds() const {
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
  auto grow = [&](const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  };
  if (volume)
    for (const auto& c : volume->geometry.world_corners()) grow(c);
  for (const bool beams : {false, true}) {
    if (beams && lo.x <= hi.x) break;
    for (const auto& mesh : meshes)
      if ((mesh.beam >= 0) == beams)
        for (const auto& v : mesh.world_vertices()) grow(v);
  }
  if (lo.x > hi.x) return {glm::dvec3(0.0), 1.0};
  return {0.5 * (lo + hi), std::max(0.5 * glm::length(hi - lo), 1e-3)};
}

std::string Scene::validate(bool mesh_geometry) const {
  if (volume) {
    if (auto why = volume->geometry.validate(); !why.empty()) return why;
    if (volume->geometry.voxel_count() !=
        std::visit([](const auto& v) { return v.size(); }, volume->voxels))
      return "voxel count does not match the volume's dimensions";
    if (auto why = transfer_function.validate(); !why.empty()) return why;
  }
  if (labels) {
    if (!volume) return "a label volume needs an intensity volume";
    if (!same_grid(labels->geometry, volume->geometry))
      return "label volume is not on the intensity volume's grid (see resample_labels)";
    if (auto why = labels->validate(); !why.empty()) return why;
  }
  for (const auto& mesh : meshes) {
    if (auto why = mesh.validate(mesh_geometry); !why.empty()) return "mesh '" + mesh.name + "': " + why;
    if (mesh.beam >= int(beams.size())) return "mesh '" + mesh.name + "' is the surface of a beam the scene lacks";
  }
  for (std::size_t b = 0; b < beams.size(); ++b)
    if (auto why = beams[b].validate(); !why.empty())
      return "beam " + std::to_string(beams[b].number) + " '" + beams[b].name + "': " + why;
  return {};
}

SceneBox beam_bounds(const Scene& scene) {
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
  auto grow = [&](const glm::dvec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  };
  if (scene.volume)
    for (const auto& c : scene.volume->geometry.world_corners()) grow(c);
  for (const auto& mesh : scene.meshes)
    if (mesh.beam < 0)
      for (const auto& v : mesh.world_vertices()) grow(v);
  if (lo.x > hi.x)
    for (const auto& beam : scene.beams)
      for (std::size_t c = 0; c < beam.shown_control_points() && c < beam.control_points.size(); ++c) {
        grow(beam.control_points[c].isocenter_mm - glm::dvec3(150.0));
        grow(beam.control_points[c].isocenter_mm + glm::dvec3(150.0));
      }
  return {lo, hi};
}

void update_beam_surfaces(Scene& scene) {
  std::erase_if(scene.meshes, [](const TriangleMesh& m) { return m.beam >= 0; });
  const SceneBox box = beam_bounds(scene);
  if (box.lo.x > box.hi.x) return;
  for (std::size_t b = 0; b < scene.beams.size(); ++b) {
    const Beam& beam = scene.beams[b];
    if (!beam.show_surface && !beam.highlight) continue;
    TriangleMesh surface = beam_surface(beam, int(b), box.lo, box.hi);
    if (!surface.triangles.empty()) scene.meshes.push_back(std::move(surface));
  }
}

}  // namespace rvx
