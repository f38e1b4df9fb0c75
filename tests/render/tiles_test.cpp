// Ray order and placement: tiles cover the projected bounds once, centre first; the cell-size
// heuristic follows its formula.
#include <gtest/gtest.h>

#include <vector>

#include "render/caster.h"
#include "render/tiles.h"
#include "render/surface/viewport_grid.h"

namespace rvx {
namespace {

TEST(Rays, CentreOutTilesCoverBoundsOnceNearestFirst) {
  const PixelRect bounds{13, 7, 170, 121};
  const int w = 200, h = 150, tile = 16;
  const auto tiles = centre_out_tiles(bounds, w, h, tile);
  std::vector<int> covered(std::size_t(w) * h, 0);
  double last = -1.0;
  for (const Tile& t : tiles) {
    ASSERT_GE(t.x0, bounds.x0);
    ASSERT_GE(t.y0, bounds.y0);
    ASSERT_LE(t.x1, bounds.x1);
    ASSERT_LE(t.y1, bounds.y1);
    for (int y = t.y0; y <= t.y1; ++y)
      for (int x = t.x0; x <= t.x1; ++x) ++covered[std::size_t(y) * w + x];
    const double dx = 0.5 * (t.x0 + t.x1 + 1) - 0.5 * w, dy = 0.5 * (t.y0 + t.y1 + 1) - 0.5 * h;
    const double d = dx * dx + dy * dy;
    EXPECT_GE(d, last);
    last = d;
  }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      ASSERT_EQ(covered[std::size_t(y) * w + x], bounds.contains(x, y) ? 1 : 0) << x << "," << y;
  // The first tile holds the viewport centre's pixel when the bounds do.
  EXPECT_TRUE(tiles.front().x0 <= w / 2 && w / 2 <= tiles.front().x1 + 1);
  EXPECT_TRUE(tiles.front().y0 <= h / 2 && h / 2 <= tiles.front().y1 + 1);
}

TEST(Rays, RendererFinishesTilesInCentreOutOrderOnOneThread) {
  Scene scene;
  scene.meshes.push_back(make_box({-10, -10, -10}, {10, 10, 10}));
  Camera cam;
  cam.width = 90;
  cam.height = 70;
  RenderSettings s;
  s.threads = 1;
  std::vector<Tile> seen;
  s.on_tile = [&](const Tile& t) { seen.push_back(t); };
  Image img;
  auto stats = render(scene, cam, s, img);
  ASSERT_TRUE(stats.ok());
  const BoundingSphere b = scene.bounds();
  const View view = make_view(cam, b.center, b.radius_mm);
  const auto expected = centre_out_tiles(projected_scene_bounds(scene, view), cam.width, cam.height, s.tile_px);
  ASSERT_EQ(seen.size(), expected.size());
  std::uint64_t pixels = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].x0, expected[i].x0);
    EXPECT_EQ(seen[i].y0, expected[i].y0);
    pixels += std::uint64_t(seen[i].x1 - seen[i].x0 + 1) * (seen[i].y1 - seen[i].y0 + 1);
  }
  EXPECT_EQ(stats->rays, pixels);
}

TEST(ViewportGrid, CellSizeHeuristicFormula) {
  // 100 rectangles of 4 x 4 px inside a 40 x 40 px object area: mean side 4 px;
  // objects' projected area 1600 px^2, summed rectangle area 1600 px^2 -> coverage 1.
  std::vector<FaceRect> rects;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) rects.push_back({4 * i, 4 * j, 4 * i + 3, 4 * j + 3});
  rects.push_back(FaceRect{});  // empty rectangles are ignored
  // cost(c) = 1600 (1 + c/4)^2 + 20 * 100 (1 + 4/c)^2: 21600, 15789, 14400, 14580 for c = 2..5.
  EXPECT_EQ(cell_size_heuristic(rects, 360, 360), 4);
  // 8 x 8 rectangles over 80 x 80 px: cost(5) = 16900 + 13520 = 30420 < cost(6) = 30489 < cost(4).
  std::vector<FaceRect> big;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) big.push_back({8 * i, 8 * j, 8 * i + 7, 8 * j + 7});
  EXPECT_EQ(cell_size_heuristic(big, 360, 360), 5);
  // No rectangles: one cell for the whole viewport.
  EXPECT_EQ(cell_size_heuristic({}, 360, 200), 360);
}

// The bounds from prepared mesh boxes are exactly Scene::bounds(), so the view does not change.
TEST(Rays, SceneBoundsFromPreparedFacesAreExact) {
  Scene scene;
  scene.meshes.push_back(make_sphere({3, -4, 5}, 17.3, 7, 9));
  scene.meshes.back().transform = glm::dmat4(0.8, 0.6, 0, 0, -0.6, 0.8, 0, 0, 0, 0, 1, 0, 12.5, -3.25, 7, 1);
  TriangleMesh points_only;  // vertices but no faces still count for Scene::bounds
  points_only.vertices = {{90, 0, 0}, {-5, -70, 3}};
  scene.meshes.push_back(points_only);
  const PreparedFaces faces = prepare_faces(scene.meshes);
  const BoundingSphere a = scene.bounds(), b = scene_bounds(scene, &faces);
  EXPECT_EQ(a.center, b.center);
  EXPECT_EQ(a.radius_mm, b.radius_mm);
  Camera cam;
  cam.width = 50;
  cam.height = 40;
  cam.azimuth_deg = 33;
  const View view = make_view(cam, a.center, a.radius_mm);
  const PixelRect r1 = projected_scene_bounds(scene, view), r2 = projected_scene_bounds(scene, view, &faces);
  EXPECT_TRUE(r1.x0 == r2.x0 && r1.y0 == r2.y0 && r1.x1 == r2.x1 && r1.y1 == r2.y1);
}

TEST(ViewportGrid, RequestedCellCountIsExact) {
  // The paper's 1,024 cells on 360 x 360: 32 x 32 cells of 11.25 px.
  Scene scene;
  scene.meshes.push_back(make_box({-10, -10, -10}, {10, 10, 10}));
  const PreparedFaces faces = prepare_faces(scene.meshes);
  const View view = make_view([] { Camera c; c.width = c.height = 360; return c; }(), {0, 0, 0}, 20.0);
  ViewportGrid grid;
  grid.prepare(faces, view, 1024);
  EXPECT_EQ(grid.cell_count(), 1024u);
  EXPECT_EQ(grid.columns(), 32);
  EXPECT_EQ(grid.cell_col(0), 0);
  EXPECT_EQ(grid.cell_col(11), 0);   // 11 * 32 / 360 = 0.98
  EXPECT_EQ(grid.cell_col(12), 1);
  EXPECT_EQ(grid.cell_col(359), 31);
}

}  // namespace
}  // namespace rvx
