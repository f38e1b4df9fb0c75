#include "render/bounding_rects.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace rvx {
namespace {

constexpr double kMarginPx = 0.01;

// Pixels whose centres lie in [lo, hi] (with the margin), clipped to the viewport.
[[gnu::always_inline]] inline PixelRect pixel_range(const View& view, double lo_x, double lo_y, double hi_x,
                                                    double hi_y) {
  if (!std::isfinite(lo_x) || !std::isfinite(lo_y) || !std::isfinite(hi_x) || !std::isfinite(hi_y))
    return {0, 0, view.width - 1, view.height - 1};
  // Pixel x has its centre at x + 0.5.
  const double x0 = std::ceil(lo_x - 0.5 - kMarginPx), x1 = std::floor(hi_x - 0.5 + kMarginPx);
  const double y0 = std::ceil(lo_y - 0.5 - kMarginPx), y1 = std::floor(hi_y - 0.5 + kMarginPx);
  if (x1 < 0.0 || y1 < 0.0 || x0 > view.width - 1 || y0 > view.height - 1) return {};
  PixelRect r;
  r.x0 = int(std::max(x0, 0.0));
  r.y0 = int(std::max(y0, 0.0));
  r.x1 = int(std::min(x1, double(view.width - 1)));
  r.y1 = int(std::min(y1, double(view.height - 1)));
  return r;
}

}  // namespace

PixelRect project_triangle_rect(const View& view, const glm::dvec3& a, const glm::dvec3& b,
                                const glm::dvec3& c) {
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  auto grow = [&](const glm::dvec3& p) {
    const glm::dvec3 s = view.project(p);
    lo_x = std::min(lo_x, s.x);
    hi_x = std::max(hi_x, s.x);
    lo_y = std::min(lo_y, s.y);
    hi_y = std::max(hi_y, s.y);
  };
  if (view.projection == Projection::parallel) {
    grow(a);
    grow(b);
    grow(c);
  } else {
    // Clip the triangle against a plane slightly nearer than the rays' near plane, so every hit a
    // ray can accept (depth >= near) lies in the projected part.
    const double clip = 0.5 * view.near_mm;
    const glm::dvec3 v[3] = {a, b, c};
    double depth[3];
    for (int i = 0; i < 3; ++i) depth[i] = glm::dot(v[i] - view.eye, view.forward);
    int kept = 0;
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      if (depth[i] >= clip) {
        grow(v[i]);
        ++kept;
      }
      if ((depth[i] >= clip) != (depth[j] >= clip)) {
        const double s = (clip - depth[i]) / (depth[j] - depth[i]);
        grow(v[i] + s * (v[j] - v[i]));
        ++kept;
      }
    }
    if (kept == 0) return {};
  }
  return pixel_range(view, lo_x, lo_y, hi_x, hi_y);
}

std::vector<PixelRect> project_face_rects(const View& view, const PreparedFaces& faces) {
  // Each vertex is projected once; a face's rectangle is then the pixel-centre range of its three
  // projected vertices, exactly as project_triangle_rect computes it. Faces reaching behind the
  // clip plane (perspective only) take project_triangle_rect's clipping path.
  const std::size_t nv = faces.world_vertices.size();
  std::vector<glm::dvec3> projected(nv);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) projected[v] = view.project(faces.world_vertices[v]);
  });
  const bool perspective = view.projection == Projection::perspective;
  const double clip = 0.5 * view.near_mm;
  std::vector<PixelRect> rects(faces.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, faces.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) {
      const glm::uvec3 t = faces.vertex_index[f];
      const glm::dvec3 &a = projected[t.x], &b = projected[t.y], &c = projected[t.z];
      if (perspective && !(a.z >= clip && b.z >= clip && c.z >= clip)) {
        rects[f] = project_triangle_rect(view, faces.world_vertices[t.x], faces.world_vertices[t.y],
                                         faces.world_vertices[t.z]);
        continue;
      }
      rects[f] = pixel_range(view, std::min({a.x, b.x, c.x}), std::min({a.y, b.y, c.y}),
                             std::max({a.x, b.x, c.x}), std::max({a.y, b.y, c.y}));
    }
  });
  return rects;
}

}  // namespace rvx
