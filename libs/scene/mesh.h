#pragma once
// A triangle mesh placed in patient space. Vertices are in the mesh's own frame;
// `transform` takes them to LPS mm (identity when the file is already in patient mm).
#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace rvx {

struct TriangleMesh {
  std::string name;
  std::vector<glm::vec3> vertices;
  std::vector<glm::uvec3> triangles;
  glm::vec4 rgba{0.9f, 0.9f, 0.9f, 1.0f};  // flat colour and opacity of one surface crossing
  glm::dmat4 transform{1.0};                 // mesh frame -> LPS mm
  // Index into Scene::beams when this is a beam's surface (see scene/beam.h); -1 otherwise.
  int beam = -1;

  // Empty string if usable; otherwise the problem (NaN coordinates, out-of-range indices...).
  // geometry false: colour and transform only, not every vertex and triangle.
  std::string validate(bool geometry = true) const;
  // Vertices with `transform` applied.
  std::vector<glm::dvec3> world_vertices() const;
};

// Where a mesh sits in patient space, as a user edits it: scaled, rotated about x, then y, then
// z (degrees), then translated (mm), all after `base` (a matrix from a file, or the placement a
// generated mesh comes with):  M = T(translate_mm) * Rz * Ry * Rx * S(scale) * base.
struct MeshPlacement {
  glm::dvec3 translate_mm{0.0};
  glm::dvec3 rotate_deg{0.0};
  glm::dvec3 scale{1.0};
  glm::dmat4 base{1.0};

  glm::dmat4 matrix() const;
  // Empty string if usable; otherwise the problem (a zero scale, a non-finite number).
  std::string validate() const;
  bool operator==(const MeshPlacement&) const = default;
};

// Edges not shared by exactly two faces (boundary or non-manifold): 0 for a closed mesh.
std::size_t open_edge_count(const TriangleMesh& mesh);

// Axis-aligned cylinder along +z of the given radius and length, closed with caps, centred on
// the origin; used by the demo scene and tests.
TriangleMesh make_cylinder(double radius_mm, double length_mm, int segments);
// Closed axis-aligned box [lo, hi].
TriangleMesh make_box(const glm::dvec3& lo, const glm::dvec3& hi);
// Closed UV sphere.
TriangleMesh make_sphere(const glm::dvec3& center, double radius_mm, int stacks, int slices);

}  // namespace rvx
