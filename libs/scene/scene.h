#pragma once
// The scene: a plain struct of what is rendered. No graph, no shared ownership.
#include <glm/glm.hpp>

#include <optional>
#include <vector>

#include "scene/beam.h"
#include "scene/classification.h"
#include "scene/label_volume.h"
#include "scene/mesh.h"
#include "scene/volume.h"

namespace rvx {

struct BoundingSphere {
  glm::dvec3 center{0.0};
  double radius_mm = 0.0;
};

struct Scene {
  std::optional<Volume> volume;
  TransferFunction transfer_function;
  // Segmentation of `volume`, on the volume's own grid (io/scene_loader resamples it there).
  std::optional<LabelVolume> labels;
  std::vector<TriangleMesh> meshes;
  // Radiotherapy beams. Each is drawn by its surface among `meshes` (TriangleMesh::beam is its
  // index here), made by update_beam_surfaces.
  std::vector<Beam> beams;
  glm::vec3 background{0.f, 0.f, 0.f};

  // The sphere the camera frames: the box of the volume and the mesh vertices (world mm), as a
  // sphere about the box centre; beam surfaces count only when there is nothing else (a beam's
  // prism reaches past the patient, and adding or hiding one must not move the view).
  BoundingSphere bounds() const;
  // Empty string if the scene can be rendered; otherwise the first problem. mesh_geometry false
  // skips the walk over every mesh vertex and triangle (see TriangleMesh::validate).
  std::string validate(bool mesh_geometry = true) const;
};

// The box the beams are cut to: the volume and every mesh that is not a beam's surface (LPS mm);
// without either, 150 mm about each isocentre shown. lo > hi when there is nothing at all.
struct SceneBox {
  glm::dvec3 lo, hi;
};
SceneBox beam_bounds(const Scene& scene);

// Replaces the beam surfaces among `meshes` by ones made from `beams` (after beams were added or
// edited, or the volume changed): a beam whose surface is off and whose highlighting is off
// gets none.
void update_beam_surfaces(Scene& scene);

}  // namespace rvx
