#pragma once
// Splits a mesh file's polygons into triangles. A fan from the first vertex is right only for
// convex polygons (a U-shaped face would lose its notch), so non-convex polygons are cut by ear
// clipping in the plane of their Newell normal.
#include <glm/glm.hpp>

#include <span>
#include <string>
#include <vector>

namespace rvx {

// Appends the triangles of `polygon` (indices into `points`, in order around the face) to `out`.
// Returns an empty string, or the problem (a self-intersecting or too large polygon); `out` is
// unchanged then. Degenerate polygons (all vertices on a line) become zero-area triangles.
std::string triangulate_polygon(std::span<const glm::vec3> points, std::span<const unsigned> polygon,
                                std::vector<glm::uvec3>& out);

}  // namespace rvx
