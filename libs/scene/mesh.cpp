#include "scene/mesh.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <map>
#include <utility>
#include <numbers>
#include <sstream>

namespace rvx {

std::string TriangleMesh::validate(bool geometry) const {
  std::ostringstream why;
  for (std::size_t v = 0; geometry && v < vertices.size(); ++v)
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(vertices[v][a])) {
        why << "vertex " << v << " has a non-finite coordinate";
        return why.str();
      }
  for (std::size_t t = 0; geometry && t < triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      if (triangles[t][c] >= vertices.size()) {
        why << "triangle " << t << " refers to vertex " << triangles[t][c] << " but the mesh has "
            << vertices.size() << " vertices";
        return why.str();
      }
  for (int a = 0; a < 4; ++a)
    if (!std::isfinite(rgba[a]) || rgba[a] < 0.f || rgba[a] > 1.f)
      return "colour and opacity must lie in 0..1";
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(transform[c][r])) return "placement transform is not finite";
  return {};
}

glm::dmat4 MeshPlacement::matrix() const {
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), translate_mm);
  m = glm::rotate(m, glm::radians(rotate_deg.z), glm::dvec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(rotate_deg.y), glm::dvec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(rotate_deg.x), glm::dvec3(1, 0, 0));
  m = glm::scale(m, scale);
  return base == glm::dmat4(1.0) ? m : m * base;
}

std::string MeshPlacement::validate() const {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(translate_mm[a]) || !std::isfinite(rotate_deg[a]) || !std::isfinite(scale[a]))
      return "placement holds a non-finite number";
    if (scale[a] == 0.0) return "scale must not be zero";
  }
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(base[c][r])) return "placement matrix is not finite";
  return {};
}

std::vector<glm::dvec3> TriangleMesh::world_vertices() const {
  std::vector<glm::dvec3> out;
  out.reserve(vertices.size());
  for (const auto& v : vertices) out.push_back(glm::dvec3(transform * glm::dvec4(glm::dvec3(v), 1.0)));
  return out;
}

std::size_t open_edge_count(const TriangleMesh& mesh) {
  std::map<std::pair<unsigned, unsigned>, int> uses;
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      unsigned a = t[e], b = t[(e + 1) % 3];
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  std::size_t n = 0;
  for (const auto& [edge, count] : uses) n += count != 2;
  return n;
}

TriangleMesh make_cylinder(double radius_mm, double length_mm, int segments) {
  TriangleMesh m;
  m.name = "cylinder";
  const double h = 0.5 * length_mm;
  for (int s = 0; s < segments; ++s) {
    const double a = 2.0 * std::numbers::pi * s / segments;
    const float x = float(radius_mm * std::cos(a)), y = float(radius_mm * std::sin(a));
    m.vertices.push_back({x, y, float(-h)});
    m.vertices.push_back({x, y, float(h)});
  }
  const unsigned bottom = unsigned(m.vertices.size());
  m.vertices.push_back({0.f, 0.f, float(-h)});
  const unsigned top = unsigned(m.vertices.size());
  m.vertices.push_back({0.f, 0.f, float(h)});
  for (int s = 0; s < segments; ++s) {
    const unsigned b0 = 2 * s, t0 = b0 + 1, b1 = 2 * ((s + 1) % segments), t1 = b1 + 1;
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
    m.triangles.push_back({bottom, b1, b0});
    m.triangles.push_back({top, t0, t1});
  }
  return m;
}

TriangleMesh make_box(const glm::dvec3& lo, const glm::dvec3& hi) {
  TriangleMesh m;
  m.name = "box";
  for (int c = 0; c < 8; ++c)
    m.vertices.push_back(glm::vec3((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z));
  const unsigned quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

TriangleMesh make_sphere(const glm::dvec3& center, double radius_mm, int stacks, int slices) {
  TriangleMesh m;
  m.name = "sphere";
  m.vertices.push_back(glm::vec3(center + glm::dvec3(0, 0, -radius_mm)));
  for (int st = 1; st < stacks; ++st) {
    const double phi = std::numbers::pi * st / stacks - 0.5 * std::numbers::pi;
    for (int sl = 0; sl < slices; ++sl) {
      const double th = 2.0 * std::numbers::pi * sl / slices;
      m.vertices.push_back(glm::vec3(center + radius_mm * glm::dvec3(std::cos(phi) * std::cos(th),
                                                                      std::cos(phi) * std::sin(th),
                                                                      std::sin(phi))));
    }
  }
  const unsigned north = unsigned(m.vertices.size());
  m.vertices.push_back(glm::vec3(center + glm::dvec3(0, 0, radius_mm)));
  auto ring = [&](int st, int sl) { return unsigned(1 + (st - 1) * slices + (sl % slices)); };
  for (int sl = 0; sl < slices; ++sl) m.triangles.push_back({0u, ring(1, sl + 1), ring(1, sl)});
  for (int st = 1; st + 1 < stacks; ++st)
    for (int sl = 0; sl < slices; ++sl) {
      m.triangles.push_back({ring(st, sl), ring(st, sl + 1), ring(st + 1, sl + 1)});
      m.triangles.push_back({ring(st, sl), ring(st + 1, sl + 1), ring(st + 1, sl)});
    }
  for (int sl = 0; sl < slices; ++sl)
    m.triangles.push_back({ring(stacks - 1, sl), ring(stacks - 1, sl + 1), north});
  return m;
}

}  // namespace rvx
