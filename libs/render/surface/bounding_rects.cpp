#include "render/surface/bounding_rects.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rvx {
namespace {

// The rectangles' margin: 0.01 px, or the reach of the rays' float arithmetic where that is more.
// Rays and the intersection tests work in float on patient coordinates, so a hit can land a few
// float ulps of the scene's coordinates (~|p| 2^-24 mm) away from where the exact projection puts
// it; far from the origin (plans around -700 mm) at extreme zoom that is a pixel or more, and a
// tighter rectangle would drop hits brute force finds.
double margin_px(const View& view) {
  const double reach_mm = glm::length(view.eye) + glm::length(view.center) + 3.0 * view.radius_mm;
  const double err_mm = 16.0 * reach_mm * 0x1p-24;
  double px;
  if (view.projection == Projection::parallel) {
    px = err_mm / view.pixel_size_mm;
  } else {
    const double nearest = std::max(glm::length(view.center - view.eye) - view.radius_mm, view.near_mm);
    px = nearest > 0.0 ? err_mm * view.focal_px / nearest : 0.0;
  }
  return std::max(0.01, std::isfinite(px) ? px : 0.01);
}

// Pixels whose centres lie in [lo, hi] (with the margin), clipped to the viewport.
PixelRect pixel_range(const View& view, double lo_x, double lo_y, double hi_x, double hi_y) {
  if (!std::isfinite(lo_x) || !std::isfinite(lo_y) || !std::isfinite(hi_x) || !std::isfinite(hi_y))
    return {0, 0, view.width - 1, view.height - 1};
  // Pixel x has its centre at x + 0.5.
  const double m = margin_px(view);
  const double x0 = std::ceil(lo_x - 0.5 - m), x1 = std::floor(hi_x - 0.5 + m);
  const double y0 = std::ceil(lo_y - 0.5 - m), y1 = std::floor(hi_y - 0.5 + m);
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

void FaceRectSums::merge(const FaceRectSums& o) {
  n += o.n;
  w += o.w;
  h += o.h;
  area += o.area;
  all = {std::min(all.x0, o.all.x0), std::min(all.y0, o.all.y0), std::max(all.x1, o.all.x1),
         std::max(all.y1, o.all.y1)};
}

FaceRectProjector::FaceRectProjector(const View& view, const PreparedFaces& faces, std::vector<glm::vec2>& projected)
    : view_(&view), faces_(&faces), vertex_index_(faces.vertex_index.data()) {
  const std::size_t nv = faces.world_vertices.size();
  projected.resize(nv);
  const bool perspective = view.projection == Projection::perspective;
  const double clip = 0.5 * view.near_mm;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // View::project's arithmetic, inlined (a million vertices per frame): parallel, pixel position
  // = centre + (q . right, -q . up) / pixel size; perspective, the same over depth / focal length.
  const glm::dvec3 eye = view.eye, right = view.right, up = view.up, forward = view.forward;
  const double cx = 0.5 * view.width, cy = 0.5 * view.height;
  const double inv_px = 1.0 / view.pixel_size_mm, focal = view.focal_px;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      const glm::dvec3 q = glm::dvec3(faces.world_vertices[v]) - eye;
      const double x = glm::dot(q, right), y = glm::dot(q, up);
      glm::vec2 p;
      if (!perspective) {
        p = glm::vec2(cx + x * inv_px, cy - y * inv_px);
      } else {
        const double depth = glm::dot(q, forward);
        p = depth >= clip ? glm::vec2(cx + focal * x / depth, cy - focal * y / depth) : glm::vec2(nan);
      }
      // Non-finite (beyond float range, or behind the clip plane) as NaN: rect() then takes the
      // exact path for its faces.
      const bool finite = (p.x - p.x == 0.f) & (p.y - p.y == 0.f);
      projected[v] = finite ? p : glm::vec2(nan);
    }
  });
  projected_ = projected.data();
  // Lane constants of rect(): (x, y, -x, -y). Clamped to just beyond the viewport first (the
  // clipped result is the same), so the integer conversions are exact; pixel x has its centre
  // at x + 0.5, so x0 = ceil(lo - 0.5 - margin) and -x1 = ceil(-hi + 0.5 - margin).
  const float w1 = float(view.width + 1), h1 = float(view.height + 1);
  const float m = float(margin_px(view));
#if defined(__SSE2__)
  sign_hi_ = _mm_setr_ps(0.f, 0.f, -0.f, -0.f);
  clamp_lo_ = _mm_setr_ps(-2.f, -2.f, -w1, -h1);
  clamp_hi_ = _mm_setr_ps(w1, h1, 2.f, 2.f);
  offset_ = _mm_setr_ps(-0.5f - m, -0.5f - m, 0.5f - m, 0.5f - m);
  clip_lo_ = _mm_setr_epi16(0, 0, std::int16_t(1 - view.width), std::int16_t(1 - view.height), 0, 0, 0, 0);
  negate_hi_ = _mm_setr_epi16(0, 0, -1, -1, 0, 0, 0, 0);
#else
  const float clo[4] = {-2.f, -2.f, -w1, -h1}, chi[4] = {w1, h1, 2.f, 2.f};
  const float off[4] = {-0.5f - m, -0.5f - m, 0.5f - m, 0.5f - m};
  const int cl[4] = {0, 0, 1 - view.width, 1 - view.height};
  for (int k = 0; k < 4; ++k) {
    clamp_lo_[k] = clo[k];
    clamp_hi_[k] = chi[k];
    offset_[k] = off[k];
    clip_lo_[k] = cl[k];
  }
#endif
}

FaceRect FaceRectProjector::exact_rect(const glm::uvec3& t) const {
  return project_triangle_rect(*view_, glm::dvec3(faces_->world_vertices[t.x]), glm::dvec3(faces_->world_vertices[t.y]),
                               glm::dvec3(faces_->world_vertices[t.z]));
}

void BoundingRects::prepare(const PreparedFaces& faces, const View& view) {
  faces_ = &faces;
  const FaceRectProjector projector(view, faces, projected_);
  rects_.resize(faces.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, faces.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t f = r.begin(); f != r.end(); ++f) rects_[f] = projector.rect(f);
  });
}

}  // namespace rvx
