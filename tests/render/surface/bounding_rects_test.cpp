// The per-frame face rectangles (float, SIMD) against the exact double-precision path, and the
// sums the cell-size heuristic reads.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "render/surface/bounding_rects.h"

namespace rvx {
namespace {

// Distance of a projected coordinate from the nearest rounding threshold of the rectangles
// (pixel centre +- the 0.01 px margin), in px.
double threshold_distance(double v) {
  double best = 1e9;
  for (double off : {0.5 - 0.01, 0.5 + 0.01}) {
    const double f = v - off;
    best = std::min(best, std::abs(f - std::round(f)));
  }
  return best;
}

TEST(BoundingRects, FastRectanglesEqualExactOnes) {
  // Random triangles, partly off the viewport and partly behind the eye under perspective; where
  // no projected vertex lies within 0.003 px of a threshold (float rounding is < 0.001 px here),
  // the fast rectangle must equal project_triangle_rect's exactly.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-150.0, 150.0);
  for (Projection projection : {Projection::parallel, Projection::perspective}) {
    Camera cam;
    cam.width = 300;
    cam.height = 200;
    cam.projection = projection;
    cam.azimuth_deg = 30;
    cam.elevation_deg = -15;
    // A scene radius of 30 mm puts the perspective eye among the vertices (some lie behind it).
    const View view = make_view(cam, {0, 0, 0}, 30.0);
    TriangleMesh mesh;
    for (int i = 0; i < 3000; ++i) mesh.vertices.push_back(glm::vec3(u(rng), u(rng), u(rng)));
    for (unsigned i = 0; i + 2 < 3000; i += 3) mesh.triangles.push_back({i, i + 1, i + 2});
    // Degenerate, tiny and edge-on faces too.
    mesh.vertices.push_back({1, 1, 1});
    mesh.triangles.push_back({3000, 3000, 3000});
    mesh.triangles.push_back({0, 0, 1});
    const PreparedFaces faces = prepare_faces({mesh});
    std::vector<glm::vec2> projected;
    const FaceRectProjector projector(view, faces, projected);
    int compared = 0, clipped = 0;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const glm::uvec3 t = faces.vertex_index[f];
      const glm::dvec3 a(faces.world_vertices[t.x]), b(faces.world_vertices[t.y]), c(faces.world_vertices[t.z]);
      bool near_threshold = false, behind = false;
      for (const glm::dvec3& p : {a, b, c}) {
        const glm::dvec3 s = view.project(p);
        if (projection == Projection::perspective && s.z < 0.5 * view.near_mm) behind = true;
        near_threshold |= threshold_distance(s.x) < 0.003 || threshold_distance(s.y) < 0.003;
      }
      clipped += behind;
      if (near_threshold && !behind) continue;
      const FaceRect fast = projector.rect(f);
      const PixelRect exact = project_triangle_rect(view, a, b, c);
      ASSERT_EQ(fast.empty(), exact.empty()) << "face " << f;
      if (exact.empty()) continue;
      EXPECT_EQ(fast.x0, exact.x0) << "face " << f;
      EXPECT_EQ(fast.y0, exact.y0) << "face " << f;
      EXPECT_EQ(fast.x1, exact.x1) << "face " << f;
      EXPECT_EQ(fast.y1, exact.y1) << "face " << f;
      ++compared;
    }
    EXPECT_GT(compared, 500);  // non-empty rectangles compared
    if (projection == Projection::perspective) {
      EXPECT_GT(clipped, 10);
    }
  }
}

TEST(BoundingRects, SumsCountOnlyNonEmptyRectangles) {
  FaceRectSums s, t;
  s.add(FaceRect{2, 3, 5, 3});   // 4 x 1
  s.add(FaceRect{});             // empty
  s.add(FaceRect{7, 1, 6, 9});   // empty (x0 > x1)
  t.add(FaceRect{10, 0, 12, 4});  // 3 x 5
  s.merge(t);
  s.merge(FaceRectSums{});
  EXPECT_EQ(s.n, 2u);
  EXPECT_EQ(s.w, 7u);
  EXPECT_EQ(s.h, 6u);
  EXPECT_EQ(s.area, 19u);
  EXPECT_EQ(s.all.x0, 2);
  EXPECT_EQ(s.all.y0, 0);
  EXPECT_EQ(s.all.x1, 12);
  EXPECT_EQ(s.all.y1, 4);
}

}  // namespace
}  // namespace rvx
