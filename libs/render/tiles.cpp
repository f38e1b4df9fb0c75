#include "render/tiles.h"

#include "render/surface/bounding_rects.h"
#include "render/surface/prepared_faces.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rvx {

BoundingSphere scene_bounds(const Scene& scene, const PreparedFaces* faces) {
  if (!faces || faces->mesh_lo.size() != scene.meshes.size()) return scene.bounds();
  // As Scene::bounds: the volume's corners and every mesh vertex, beams only when nothing else.
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(std::numeric_limits<double>::lowest());
  if (scene.volume)
    for (const auto& c : scene.volume->geometry.world_corners()) {
      lo = glm::min(lo, c);
      hi = glm::max(hi, c);
    }
  for (const bool beams : {false, true}) {
    if (beams && lo.x <= hi.x) break;
    for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
      if (scene.meshes[m].vertices.empty() || (scene.meshes[m].beam >= 0) != beams) continue;
      lo = glm::min(lo, faces->mesh_lo[m]);
      hi = glm::max(hi, faces->mesh_hi[m]);
    }
  }
  if (lo.x > hi.x) return {glm::dvec3(0.0), 1.0};
  return {0.5 * (lo + hi), std::max(0.5 * glm::length(hi - lo), 1e-3)};
}

PixelRect projected_scene_bounds(const Scene& scene, const View& view, const PreparedFaces* faces) {
  PixelRect total;
  bool any = false;
  auto add = [&](const PixelRect& r) {
    if (r.empty()) return;
    if (!any) {
      total = r;
      any = true;
      return;
    }
    total.x0 = std::min(total.x0, r.x0);
    total.y0 = std::min(total.y0, r.y0);
    total.x1 = std::max(total.x1, r.x1);
    total.y1 = std::max(total.y1, r.y1);
  };
  // The box's 12 triangles as faces give the same conservative rectangle (near clipping included)
  // as the meshes get.
  auto add_box = [&](const std::array<glm::dvec3, 8>& c) {
    static constexpr int tris[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                                        {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
    for (const auto& t : tris) add(project_triangle_rect(view, c[t[0]], c[t[1]], c[t[2]]));
  };
  if (scene.volume) add_box(scene.volume->geometry.world_corners());
  const bool boxes = faces && faces->mesh_lo.size() == scene.meshes.size();
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const TriangleMesh& mesh = scene.meshes[m];
    if (mesh.triangles.empty()) continue;
    glm::dvec3 lo(1e300), hi(-1e300);
    if (boxes) {
      lo = faces->mesh_lo[m];
      hi = faces->mesh_hi[m];
    } else {
      for (const auto& v : mesh.world_vertices()) {
        lo = glm::min(lo, v);
        hi = glm::max(hi, v);
      }
    }
    std::array<glm::dvec3, 8> corners;
    for (int c = 0; c < 8; ++c)
      corners[c] = {(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z};
    add_box(corners);
  }
  return total;
}

std::vector<Tile> centre_out_tiles(const PixelRect& bounds, int width, int height, int tile_px, bool aligned) {
  std::vector<Tile> tiles;
  if (bounds.empty()) return tiles;
  const int ys = aligned ? bounds.y0 - bounds.y0 % tile_px : bounds.y0;
  const int xs = aligned ? bounds.x0 - bounds.x0 % tile_px : bounds.x0;
  for (int y = ys; y <= bounds.y1; y += tile_px)
    for (int x = xs; x <= bounds.x1; x += tile_px)
      tiles.push_back({std::max(x, bounds.x0), std::max(y, bounds.y0), std::min(x + tile_px - 1, bounds.x1),
                       std::min(y + tile_px - 1, bounds.y1)});
  const double cx = 0.5 * width, cy = 0.5 * height;
  auto dist2 = [&](const Tile& t) {
    const double dx = 0.5 * (t.x0 + t.x1 + 1) - cx, dy = 0.5 * (t.y0 + t.y1 + 1) - cy;
    return dx * dx + dy * dy;
  };
  std::stable_sort(tiles.begin(), tiles.end(),
                   [&](const Tile& a, const Tile& b) { return dist2(a) < dist2(b); });
  return tiles;
}

}  // namespace rvx
