#pragma once
// Rays for checking a ray-triangle test on closed meshes: a ray that starts outside a closed mesh
// and leaves it must meet the surface an even number of times. Rays aimed exactly at shared
// edges and vertices are where a test that is not watertight misses both faces or hits both.
#include <cstdint>
#include <vector>

#include "render/surface/methods.h"
#include "render/surface/prepared_faces.h"
#include "scene/mesh.h"

namespace rvx {

// Closed axis-aligned cube [0, n]^3 whose faces are n x n grids of unit squares (two triangles
// each): every vertex has integer coordinates, so axis-aligned rays through integer points go
// exactly through shared edges and vertices.
TriangleMesh make_grid_cube(int n);

// `count` rays from outside the mesh's bounding sphere toward random points inside it.
std::vector<FloatRay> random_rays_through(const TriangleMesh& mesh, int count, std::uint32_t seed);

// For every vertex and every edge midpoint of `mesh`, a ray from outside aimed at it along a
// random direction.
std::vector<FloatRay> rays_at_shared_features(const TriangleMesh& mesh, std::uint32_t seed);

// Rays along +x, +y and +z through every integer point of the faces of make_grid_cube(n),
// starting 1 unit outside: exactly through its shared edges and vertices (the rays of a parallel
// view whose pixel centres sit on the cube's vertices).
std::vector<FloatRay> axis_rays_through_grid_cube(int n);

struct OddRayCount {
  std::uint64_t rays = 0;
  std::uint64_t odd = 0;        // rays with an odd number of intersections
  std::uint64_t hits = 0;       // intersections over all rays
};

// Every face of `faces` against every ray (brute force, so nothing but the test decides).
OddRayCount count_odd_rays(const PreparedFaces& faces, const std::vector<FloatRay>& rays,
                           IntersectTest test);

}  // namespace rvx
