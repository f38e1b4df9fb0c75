#include "io/polygon_triangulation.h"

#include <cmath>
#include <cstdint>

namespace rvx {
namespace {

// Ear clipping is quadratic in the vertex count; a face larger than this is not a model's face.
constexpr std::size_t kMaxPolygonVertices = 65536;
// Bound on point-in-triangle tests for one polygon, so a hostile file cannot stall the reader.
constexpr std::uint64_t kMaxTests = 200'000'000;

double cross2(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

}  // namespace

std::string triangulate_polygon(std::span<const glm::vec3> points, std::span<const unsigned> polygon,
                                std::vector<glm::uvec3>& out) {
  const std::size_t n = polygon.size();
  if (n < 3) return "polygon has fewer than 3 vertices";
  if (n == 3) {
    out.push_back({polygon[0], polygon[1], polygon[2]});
    return {};
  }
  if (n > kMaxPolygonVertices) return "polygon has " + std::to_string(n) + " vertices (at most 65536 supported)";
  // Newell normal: robust for non-planar and non-convex polygons.
  glm::dvec3 normal(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 a(points[polygon[i]]), b(points[polygon[(i + 1) % n]]);
    normal += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
  }
  const glm::dvec3 m = glm::abs(normal);
  const int axis = m.x >= m.y && m.x >= m.z ? 0 : (m.y >= m.z ? 1 : 2);
  auto fan = [&] {
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({polygon[0], polygon[i], polygon[i + 1]});
  };
  if (!(m[axis] > 0.0)) {  // all on a line (or one point): zero area whichever way it is cut
    fan();
    return {};
  }
  // Project onto the plane of the two other axes, oriented so the polygon runs counter-clockwise.
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const bool flip = normal[axis] < 0.0;
  std::vector<glm::dvec2> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 q(points[polygon[i]]);
    p[i] = flip ? glm::dvec2(q[v], q[u]) : glm::dvec2(q[u], q[v]);
  }
  bool convex = true;
  for (std::size_t i = 0; i < n && convex; ++i) convex = cross2(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) >= 0.0;
  if (convex) {
    fan();
    return {};
  }
  std::vector<std::size_t> prev(n), next(n);
  for (std::size_t i = 0; i < n; ++i) {
    prev[i] = (i + n - 1) % n;
    next[i] = (i + 1) % n;
  }
  auto reflex = [&](std::size_t i) { return cross2(p[prev[i]], p[i], p[next[i]]) <= 0.0; };
  std::vector<glm::uvec3> tris;
  tris.reserve(n - 2);
  std::uint64_t tests = 0;
  std::size_t left = n, i = 0, since_ear = 0;
  while (left > 3) {
    const std::size_t a = prev[i], c = next[i];
    bool ear = !reflex(i);
    // No other remaining vertex may lie inside or on the candidate triangle.
    for (std::size_t k = next[c]; ear && k != a; k = next[k]) {
      if (++tests > kMaxTests) return "polygon of " + std::to_string(n) + " vertices is too complex to triangulate";
      if (p[k] == p[a] || p[k] == p[i] || p[k] == p[c]) continue;
      ear = !(cross2(p[a], p[i], p[k]) >= 0.0 && cross2(p[i], p[c], p[k]) >= 0.0 && cross2(p[c], p[a], p[k]) >= 0.0);
    }
    if (!ear && since_ear >= left) {
      // A full turn without an ear: a simple polygon always has one, unless collinear vertices
      // hide it; such a vertex is cut off as a zero-area triangle.
      if (std::abs(cross2(p[a], p[i], p[c])) <= 1e-12 * glm::dot(p[c] - p[a], p[c] - p[a])) ear = true;
      else if (since_ear >= 2 * left) return "polygon is self-intersecting (no valid triangulation)";
    }
    if (ear) {
      tris.push_back({polygon[a], polygon[i], polygon[c]});
      next[a] = c;
      prev[c] = a;
      --left;
      i = c;
      since_ear = 0;
    } else {
      i = next[i];
      ++since_ear;
    }
  }
  tris.push_back({polygon[prev[i]], polygon[i], polygon[next[i]]});
  out.insert(out.end(), tris.begin(), tris.end());
  return {};
}

}  // namespace rvx
