#include "render/volume/occupied_depth.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace rvx {

namespace {

// d as a float no greater (down) or no less (up) than d.
float round_down(double d) {
  const float f = float(d);
  return double(f) > d ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

}  // namespace

void build_occupied_depth(const EmptySpaceMap& map, const View& view, const glm::dmat4& index_to_world, int x0, int y0,
                          int x1, int y1, OccupiedDepth& out) {
  constexpr float inf = std::numeric_limits<float>::infinity();
  out.x0 = x0;
  out.y0 = y0;
  out.width = std::max(0, x1 - x0 + 1);
  out.height = std::max(0, y1 - y0 + 1);
  const std::size_t n = std::size_t(out.width) * std::size_t(out.height);
  out.front.resize(n);
  out.boxes.clear();
  if (n == 0) return;
  const glm::ivec3 sc = super_count(map.count);
  constexpr double side = double(kBrickCells << kSuperBrickShift);
  const bool parallel = view.projection == Projection::parallel;
  for (const std::uint32_t s : map.shell) {
    const int sx = int(s % std::uint32_t(sc.x)), sy = int(s / std::uint32_t(sc.x) % std::uint32_t(sc.y)),
              sz = int(s / (std::uint32_t(sc.x) * std::uint32_t(sc.y)));
    // The super-brick's cells [side S, side (S + 1)) grown by one voxel.
    const glm::dvec3 lo = glm::dvec3(sx, sy, sz) * side - 1.0, hi = glm::dvec3(sx + 1, sy + 1, sz + 1) * side + 1.0;
    double px_lo = std::numeric_limits<double>::infinity(), px_hi = -px_lo, py_lo = px_lo, py_hi = -px_lo;
    double t_lo = px_lo;
    bool whole = false;  // a corner at or behind the eye's plane (perspective): every pixel
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 idx(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
      const glm::dvec3 w = glm::dvec3(index_to_world * glm::dvec4(idx, 1.0));
      const glm::dvec3 p = view.project(w);
      // A ray's t: the depth along forward for a parallel view; for a perspective one the
      // distance from the eye, no less than the depth (unit directions).
      t_lo = std::min(t_lo, p.z);
      if (!parallel && !(p.z > 0.0)) whole = true;
      px_lo = std::min(px_lo, p.x);
      px_hi = std::max(px_hi, p.x);
      py_lo = std::min(py_lo, p.y);
      py_hi = std::max(py_hi, p.y);
    }
    // Pixel x's ray passes through x + 0.5; one pixel more either side for rounding.
    OccupiedDepth::Box b{x0, x1, y0, y1, std::isnan(t_lo) ? -inf : round_down(t_lo)};
    if (!whole && std::isfinite(px_lo) && std::isfinite(px_hi) && std::isfinite(py_lo) && std::isfinite(py_hi)) {
      const double lim = 1e9;
      b.xa = int(std::max(double(x0), std::min(lim, std::ceil(px_lo - 0.5) - 1.0)));
      b.xb = int(std::min(double(x1), std::max(-lim, std::floor(px_hi - 0.5) + 1.0)));
      b.ya = int(std::max(double(y0), std::min(lim, std::ceil(py_lo - 0.5) - 1.0)));
      b.yb = int(std::min(double(y1), std::max(-lim, std::floor(py_hi - 0.5) + 1.0)));
    }
    if (b.xa <= b.xb && b.ya <= b.yb) out.boxes.push_back(b);
  }
  out.splats = out.boxes.size();
  // Bands of rows in parallel, each from every box over it (a minimum: in any order the same).
  tbb::parallel_for(tbb::blocked_range<int>(y0, y1 + 1, 16), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y != rows.end(); ++y) {
      std::fill_n(out.front.data() + out.at(x0, y), out.width, inf);
    }
    for (const OccupiedDepth::Box& b : out.boxes) {
      const int ya = std::max(b.ya, rows.begin()), yb = std::min(b.yb, rows.end() - 1);
      const int m = b.xb - b.xa + 1;
      for (int y = ya; y <= yb; ++y) {
        float* f = out.front.data() + out.at(b.xa, y);
        for (int i = 0; i < m; ++i) f[i] = std::min(f[i], b.front);
      }
    }
  });
}

}  // namespace rvx
