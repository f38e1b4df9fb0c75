#pragma once
// The scene's faces in the form the hit tests read, built once per scene (they do not depend on
// the view): world positions in float, Badouel's planes, and the mesh each face belongs to.
#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

#include "render/surface/intersect.h"
#include "scene/mesh.h"

namespace rvx {

// All faces of all meshes of a scene in world mm, concatenated: mesh m's faces are
// [first_face[m], first_face[m+1]). Inside a mesh the faces are in Morton order of their
// centroids (see prepare_faces); source_face gives each one's index in its mesh's triangles.
struct PreparedFaces {
  std::vector<BadouelFace> faces;
  std::vector<glm::vec3> world_positions;  // 3 per face, for the watertight test
  // All meshes' vertices in world mm, concatenated; float like the hit tests' data (a frame
  // reads all of them to project them, so half the bytes of double).
  std::vector<glm::vec3> world_vertices;
  std::vector<glm::uvec3> vertex_index;     // per face, into world_vertices (projected once each)
  std::vector<glm::dvec3> mesh_lo, mesh_hi;  // per mesh: box of all its world vertices (lo > hi: none)
  std::vector<std::uint32_t> mesh_of_face;
  std::vector<std::uint32_t> source_face;   // per face: index into its mesh's triangles
  std::vector<std::uint32_t> first_face;
  std::size_t size() const { return faces.size(); }
};

// In parallel over faces; the result does not depend on the thread count.
PreparedFaces prepare_faces(const std::vector<TriangleMesh>& meshes);
}  // namespace rvx
