// Ray-triangle tests: analytic hits, degenerate faces, and watertightness on closed meshes.
#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "bench/closed_mesh_rays.h"
#include "render/surface/ray_tester.h"
#include "test_support.h"

namespace rvx {
namespace {

bool hit(IntersectTest test, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c,
         const FloatRay& ray, float& t) {
  TriangleMesh m;
  m.vertices = {a, b, c};
  m.triangles = {{0, 1, 2}};
  const PreparedFaces faces = prepare_faces({m});
  if (test == IntersectTest::watertight) return RayTester<IntersectTest::watertight>(ray).hit(faces, 0, t);
  return RayTester<IntersectTest::badouel>(ray).hit(faces, 0, t);
}

TEST(Intersect, AnalyticHitBothTests) {
  // Triangle in the plane y = 5; ray from the origin along a known direction.
  const glm::vec3 a(-10, 5, -10), b(10, 5, -10), c(0, 5, 10);
  const glm::vec3 dir = glm::normalize(glm::vec3(0.1f, 1.f, 0.2f));
  for (auto test : {IntersectTest::badouel, IntersectTest::watertight}) {
    float t = -1;
    ASSERT_TRUE(hit(test, a, b, c, {{0, 0, 0}, dir, 0.f}, t)) << to_string(test);
    EXPECT_NEAR(t, 5.0 / dir.y, 1e-4) << to_string(test);
    // Reversed winding hits too (no culling).
    ASSERT_TRUE(hit(test, a, c, b, {{0, 0, 0}, dir, 0.f}, t));
    // Behind the ray start, and beyond t_min.
    EXPECT_FALSE(hit(test, a, b, c, {{0, 10, 0}, dir, 0.f}, t));
    EXPECT_FALSE(hit(test, a, b, c, {{0, 0, 0}, dir, 6.f}, t));
    // Outside the triangle.
    EXPECT_FALSE(hit(test, a, b, c, {{30, 0, 0}, dir, 0.f}, t));
  }
}

TEST(Intersect, DegenerateAndEdgeOnFacesAreNeverHit) {
  const glm::vec3 dir(0, 1, 0);
  for (auto test : {IntersectTest::badouel, IntersectTest::watertight}) {
    float t;
    // Zero area: a point, and collinear vertices, with the ray through them.
    EXPECT_FALSE(hit(test, {0, 5, 0}, {0, 5, 0}, {0, 5, 0}, {{0, 0, 0}, dir, 0.f}, t));
    EXPECT_FALSE(hit(test, {-1, 5, 0}, {0, 5, 0}, {1, 5, 0}, {{0, 0, 0}, dir, 0.f}, t));
    // Edge-on: the plane x = 0 contains the ray.
    EXPECT_FALSE(hit(test, {0, 2, -1}, {0, 8, -1}, {0, 5, 3}, {{0, 0, 0}, dir, 0.f}, t));
  }
}

// A fan of triangles around a shared vertex, and two triangles sharing an edge: a ray exactly
// through the shared vertex or edge meets exactly one face, from either side.
TEST(Intersect, WatertightCountsSharedVertexAndEdgeOnce) {
  TriangleMesh fan;
  fan.vertices.push_back({0, 0, 0});
  const int n = 7;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    fan.vertices.push_back(glm::vec3(float(4 * std::cos(a)), float(3 * std::sin(a)), 0.f));
  }
  for (int i = 0; i < n; ++i) fan.triangles.push_back({0u, unsigned(1 + i), unsigned(1 + (i + 1) % n)});
  const PreparedFaces faces = prepare_faces({fan});
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int k = 0; k < 200; ++k) {
    glm::vec3 d = glm::normalize(glm::vec3(u(rng), u(rng), k % 2 ? 1.f : -1.f));
    // Through the centre vertex, and through the midpoint of spoke 0 and of spoke 3.
    for (const glm::vec3 target : {glm::vec3(0.f), 0.5f * fan.vertices[1], 0.5f * fan.vertices[4]}) {
      const FloatRay ray{target - 10.f * d, d, 0.f};
      const OddRayCount c = count_odd_rays(faces, {ray}, IntersectTest::watertight);
      ASSERT_EQ(c.hits, 1u) << "direction " << k;
    }
  }
  // Axis-aligned rays exactly through the vertex and along integer grid lines.
  const OddRayCount c = count_odd_rays(faces, {{{0, 0, -5}, {0, 0, 1}, 0.f}}, IntersectTest::watertight);
  EXPECT_EQ(c.hits, 1u);
}

TEST(Intersect, WatertightGivesNoOddRaysThroughClosedMeshes) {
  const TriangleMesh cube = make_grid_cube(6);
  ASSERT_EQ(cube.triangles.size(), 6u * 6 * 6 * 2);
  const PreparedFaces cube_faces = prepare_faces({cube});
  // Axis rays through every vertex and edge of the grid: interior points meet 2 faces.
  const auto axis_rays = axis_rays_through_grid_cube(6);
  const OddRayCount axis = count_odd_rays(cube_faces, axis_rays, IntersectTest::watertight);
  EXPECT_EQ(axis.rays, 3u * 7 * 7);
  EXPECT_EQ(axis.odd, 0u);
  for (const auto& ray : axis_rays) {
    const glm::vec3 o = ray.origin;
    bool interior = true;
    for (int a = 0; a < 3; ++a)
      if (ray.dir[a] == 0.f && (o[a] == 0.f || o[a] == 6.f)) interior = false;
    if (!interior) continue;
    EXPECT_EQ(count_odd_rays(cube_faces, {ray}, IntersectTest::watertight).hits, 2u);
  }
  EXPECT_EQ(count_odd_rays(cube_faces, rays_at_shared_features(cube, 3), IntersectTest::watertight).odd, 0u);
  EXPECT_EQ(count_odd_rays(cube_faces, random_rays_through(cube, 2000, 4), IntersectTest::watertight).odd, 0u);

  TriangleMesh sphere = make_sphere({1.5, -2.25, 0.75}, 10.0, 9, 13);
  const PreparedFaces sphere_faces = prepare_faces({sphere});
  const auto features = rays_at_shared_features(sphere, 5);
  EXPECT_EQ(features.size(), sphere.vertices.size() + 3 * sphere.triangles.size() / 2);
  EXPECT_EQ(count_odd_rays(sphere_faces, features, IntersectTest::watertight).odd, 0u);
  EXPECT_EQ(count_odd_rays(sphere_faces, random_rays_through(sphere, 2000, 6), IntersectTest::watertight).odd, 0u);
}

// prepare_faces stores each mesh's faces in Morton order of their centroids and renumbers the
// vertices: the faces must be a permutation of the mesh's triangles (source_face), each with its
// own placed vertices, inside its mesh's range.
TEST(Intersect, PreparedFacesArePermutedTrianglesOfTheirMesh) {
  TriangleMesh a = make_sphere({10, -5, 3}, 20.0, 12, 24);
  TriangleMesh b = make_box({-30, -10, -5}, {-20, 10, 5});
  b.transform = glm::translate(glm::dmat4(1.0), glm::dvec3(3, 4, 5));
  const std::vector<TriangleMesh> meshes = {a, b};
  const PreparedFaces faces = prepare_faces(meshes);
  ASSERT_EQ(faces.size(), a.triangles.size() + b.triangles.size());
  ASSERT_EQ(faces.first_face, (std::vector<std::uint32_t>{0, std::uint32_t(a.triangles.size()),
                                                          std::uint32_t(faces.size())}));
  for (std::uint32_t m = 0; m < meshes.size(); ++m) {
    const auto world = meshes[m].world_vertices();
    std::vector<int> seen(meshes[m].triangles.size(), 0);
    for (std::uint32_t f = faces.first_face[m]; f < faces.first_face[m + 1]; ++f) {
      EXPECT_EQ(faces.mesh_of_face[f], m);
      const std::uint32_t t = faces.source_face[f];
      ASSERT_LT(t, meshes[m].triangles.size());
      ++seen[t];
      for (int c = 0; c < 3; ++c) {
        const glm::vec3 expected(world[meshes[m].triangles[t][c]]);
        EXPECT_EQ(faces.world_positions[3 * f + c], expected);
        EXPECT_EQ(faces.world_vertices[faces.vertex_index[f][c]], expected);
      }
    }
    for (int n : seen) EXPECT_EQ(n, 1);
  }
}

// The order itself: Morton codes of the centroids (10 bits per axis over the mesh's box, x in the
// lowest bit of each triple) never decrease along the prepared faces, and equal codes keep the
// mesh's order. The codes here are interleaved bit by bit, independently of prepare_faces.
TEST(Intersect, PreparedFacesFollowTheMortonOrderOfTheirCentroids) {
  TriangleMesh m = make_sphere({3, -7, 11}, 25.0, 40, 64);
  m.transform = glm::rotate(glm::dmat4(1.0), 0.4, glm::dvec3(1, 1, 0));
  const PreparedFaces faces = prepare_faces({m});
  const auto world = m.world_vertices();
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const auto& v : world) {
    lo = glm::min(lo, glm::dvec3(v));
    hi = glm::max(hi, glm::dvec3(v));
  }
  auto code = [&](std::uint32_t t) {
    const glm::uvec3 tri = m.triangles[t];
    const glm::dvec3 c = (glm::dvec3(world[tri.x]) + glm::dvec3(world[tri.y]) + glm::dvec3(world[tri.z])) / 3.0;
    const glm::dvec3 q = glm::clamp(c - lo, 0.0, 1e300) / (hi - lo) * 1023.0;
    const std::uint32_t axis[3] = {std::uint32_t(q.x), std::uint32_t(q.y), std::uint32_t(q.z)};
    std::uint32_t out = 0;
    for (int bit = 0; bit < 10; ++bit)
      for (int a = 0; a < 3; ++a) out |= ((axis[a] >> bit) & 1u) << (3 * bit + a);
    return out;
  };
  ASSERT_EQ(faces.size(), m.triangles.size());
  for (std::size_t f = 1; f < faces.size(); ++f) {
    const std::uint32_t a = code(faces.source_face[f - 1]), b = code(faces.source_face[f]);
    ASSERT_LE(a, b) << f;
    if (a == b) {
      ASSERT_LT(faces.source_face[f - 1], faces.source_face[f]) << f;
    }
  }
}

}  // namespace
}  // namespace rvx

#if defined(__SSE2__)
namespace rvx {
namespace {

// Four faces at a time against the one-face test, bit for bit (hit or not, and t), on random
// triangles and rays, with degenerate faces, rays in a face's plane, rays through vertices and
// edges, and t_min in front of, inside and behind the faces.
TEST(Intersect, FourFaceBadouelIsBitwiseTheOneFaceTest) {
  test::XorShift32 next{2024};
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * double(next() % 1000001) / 1e6; };
  std::vector<BadouelFace> faces;
  std::vector<std::array<glm::dvec3, 3>> corners;
  for (int i = 0; i < 400; ++i) {
    std::array<glm::dvec3, 3> v;
    for (auto& p : v) p = {uniform(-10, 10), uniform(-10, 10), uniform(-10, 10)};
    if (i % 37 == 0) v[2] = v[1];                          // degenerate
    if (i % 41 == 0) v[2] = 0.5 * (v[0] + v[1]);           // collinear
    if (i % 43 == 0) v[1].z = v[2].z = v[0].z;             // axis-aligned
    faces.push_back(prepare_badouel(v[0], v[1], v[2]));
    corners.push_back(v);
  }
  std::size_t hits = 0, tests = 0;
  for (int r = 0; r < 3000; ++r) {
    FloatRay ray;
    ray.origin = glm::vec3(uniform(-20, 20), uniform(-20, 20), uniform(-20, 20));
    const std::size_t aim = next() % faces.size();
    const auto& c = corners[aim];
    // At a random point of one face, at a vertex, or at an edge's midpoint.
    const int kind = int(next() % 4);
    const glm::dvec3 target = kind == 0 ? c[0] : kind == 1 ? 0.5 * (c[0] + c[1]) : (c[0] + c[1] + c[2]) / 3.0 + glm::dvec3(uniform(-2, 2), uniform(-2, 2), uniform(-2, 2));
    ray.dir = glm::vec3(glm::normalize(target - glm::dvec3(ray.origin)));
    if (r % 29 == 0) ray.dir.z = 0.f;  // parallel to the axis-aligned faces
    ray.t_min = r % 3 == 0 ? 0.f : float(uniform(-5, 30));
    for (std::size_t f0 = 0; f0 + 4 <= faces.size(); f0 += 4) {
      const BadouelFace* four[4] = {&faces[f0], &faces[f0 + 1], &faces[f0 + 2], &faces[f0 + 3]};
      float t4[4];
      const int bits = intersect_badouel4(four, ray, t4);
      for (int k = 0; k < 4; ++k) {
        float t = 0.f;
        const bool hit = intersect_badouel(faces[f0 + std::size_t(k)], ray, t);
        ASSERT_EQ(bool(bits >> k & 1), hit) << "ray " << r << " face " << f0 + std::size_t(k);
        if (hit) ASSERT_EQ(std::memcmp(&t, &t4[k], sizeof t), 0) << t << " " << t4[k];
        hits += hit;
        ++tests;
      }
    }
  }
  EXPECT_GT(hits, tests / 200);  // the case is not all misses
}

}  // namespace
}  // namespace rvx
#endif
