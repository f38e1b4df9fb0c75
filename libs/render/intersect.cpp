#include "render/intersect.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <cmath>

namespace rvx {

BadouelFace prepare_badouel(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 n = glm::cross(b - a, c - a);
  BadouelFace f;
  f.normal = glm::vec3(n);
  const glm::vec3 v0(a);
  f.plane_d = -glm::dot(f.normal, v0);
  const glm::dvec3 an = glm::abs(n);
  const int k = (an.x >= an.y && an.x >= an.z) ? 0 : (an.y >= an.z ? 1 : 2);
  f.i1 = std::uint8_t(k == 0 ? 1 : 0);
  f.i2 = std::uint8_t(k == 2 ? 1 : 2);
  f.a1 = v0[f.i1];
  f.a2 = v0[f.i2];
  const double u1 = b[f.i1] - a[f.i1], v1 = b[f.i2] - a[f.i2];
  const double u2 = c[f.i1] - a[f.i1], v2 = c[f.i2] - a[f.i2];
  const double den = u1 * v2 - u2 * v1;
  if (den == 0.0 || !std::isfinite(1.0 / den)) {
    f.normal = glm::vec3(0.f);  // zero area where it is tested: never hit
    f.u1 = f.v1 = f.u2 = f.v2 = 0.f;
    return f;
  }
  f.u1 = float(u1 / den);
  f.v1 = float(v1 / den);
  f.u2 = float(u2 / den);
  f.v2 = float(v2 / den);
  return f;
}

const char* to_string(IntersectTest test) {
  return test == IntersectTest::badouel ? "badouel" : "watertight";
}

PreparedFaces prepare_faces(const std::vector<TriangleMesh>& meshes) {
  PreparedFaces out;
  std::size_t total = 0;
  for (const auto& m : meshes) total += m.triangles.size();
  out.faces.resize(total);
  out.world_positions.resize(3 * total);
  out.mesh_of_face.resize(total);
  std::size_t vertices = 0;
  for (const auto& m : meshes) vertices += m.vertices.size();
  out.world_vertices.resize(vertices);
  out.vertex_index.resize(total);
  std::size_t first = 0, first_vertex = 0;
  for (std::uint32_t mi = 0; mi < meshes.size();
       first += meshes[mi].triangles.size(), first_vertex += meshes[mi].vertices.size(), ++mi) {
    out.first_face.push_back(std::uint32_t(first));
    const TriangleMesh& mesh = meshes[mi];
    // World vertices once per vertex, in parallel (a million-face mesh is re-prepared per frame).
    glm::dvec3* world = out.world_vertices.data() + first_vertex;
    const bool identity = mesh.transform == glm::dmat4(1.0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.vertices.size(), 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t v = r.begin(); v != r.end(); ++v)
                          world[v] = identity ? glm::dvec3(mesh.vertices[v])
                                              : glm::dvec3(mesh.transform * glm::dvec4(glm::dvec3(mesh.vertices[v]), 1.0));
                      });
    using Box = std::pair<glm::dvec3, glm::dvec3>;
    const Box box = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, mesh.vertices.size(), 4096), Box{glm::dvec3(1e300), glm::dvec3(-1e300)},
        [&](const tbb::blocked_range<std::size_t>& r, Box b) {
          for (std::size_t v = r.begin(); v != r.end(); ++v) {
            b.first = glm::min(b.first, world[v]);
            b.second = glm::max(b.second, world[v]);
          }
          return b;
        },
        [](Box a, const Box& b) { return Box{glm::min(a.first, b.first), glm::max(a.second, b.second)}; });
    out.mesh_lo.push_back(box.first);
    out.mesh_hi.push_back(box.second);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.triangles.size(), 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t t = r.begin(); t != r.end(); ++t) {
                          const glm::uvec3 tri = mesh.triangles[t];
                          const std::size_t fi = first + t;
                          out.faces[fi] = prepare_badouel(world[tri.x], world[tri.y], world[tri.z]);
                          out.world_positions[3 * fi] = glm::vec3(world[tri.x]);
                          out.world_positions[3 * fi + 1] = glm::vec3(world[tri.y]);
                          out.world_positions[3 * fi + 2] = glm::vec3(world[tri.z]);
                          out.mesh_of_face[fi] = mi;
                          out.vertex_index[fi] = tri + glm::uvec3(unsigned(first_vertex));
                        }
                      });
  }
  out.first_face.push_back(std::uint32_t(out.faces.size()));
  return out;
}

}  // namespace rvx
