#include "render/intersect.h"

#include <cmath>

namespace rvx {

const char* to_string(IntersectTest test) {
  return test == IntersectTest::badouel ? "badouel" : "watertight";
}

PreparedFaces prepare_faces(const std::vector<TriangleMesh>& meshes) {
  PreparedFaces out;
  std::size_t total = 0;
  for (const auto& m : meshes) total += m.triangles.size();
  out.faces.reserve(total);
  out.world_positions.reserve(3 * total);
  out.mesh_of_face.reserve(total);
  for (std::uint32_t mi = 0; mi < meshes.size(); ++mi) {
    out.first_face.push_back(std::uint32_t(out.faces.size()));
    const std::vector<glm::dvec3> world = meshes[mi].world_vertices();
    for (const auto& tri : meshes[mi].triangles) {
      const glm::dvec3 a = world[tri.x], b = world[tri.y], c = world[tri.z];
      const glm::dvec3 n = glm::cross(b - a, c - a);
      BadouelFace f;
      f.normal = glm::vec3(n);
      f.v0 = glm::vec3(a);
      f.plane_d = -glm::dot(f.normal, f.v0);
      const glm::dvec3 an = glm::abs(n);
      const int k = (an.x >= an.y && an.x >= an.z) ? 0 : (an.y >= an.z ? 1 : 2);
      f.i1 = std::uint8_t(k == 0 ? 1 : 0);
      f.i2 = std::uint8_t(k == 2 ? 1 : 2);
      f.u1 = float(b[f.i1] - a[f.i1]);
      f.v1 = float(b[f.i2] - a[f.i2]);
      f.u2 = float(c[f.i1] - a[f.i1]);
      f.v2 = float(c[f.i2] - a[f.i2]);
      const double den = double(f.u1) * f.v2 - double(f.u2) * f.v1;
      f.inv_den = den != 0.0 ? float(1.0 / den) : 0.f;
      if (den == 0.0) f.normal = glm::vec3(0.f);  // zero area where it is tested: never hit
      out.faces.push_back(f);
      out.world_positions.push_back(glm::vec3(a));
      out.world_positions.push_back(glm::vec3(b));
      out.world_positions.push_back(glm::vec3(c));
      out.mesh_of_face.push_back(mi);
    }
  }
  out.first_face.push_back(std::uint32_t(out.faces.size()));
  return out;
}

}  // namespace rvx
