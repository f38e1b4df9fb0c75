#include "render/refine.h"

#include <algorithm>

namespace rvx {
namespace {

// A tile pixel's state under refinement.
enum State : std::uint8_t { kUndecided, kInterpolated, kToCast };
// kSeeded: a block corner, cast before the tiles (its pixel written then).
enum Ray : std::uint8_t { kNotCast, kQueued, kCastDone, kSeeded };

bool block_is_smooth(const RefineCaster& caster, const RefinePoint* const c[4], const PixelRect& block,
                     float tolerance) {
  if (!corners_agree(c, tolerance)) return false;
  if (!caster.has_faces) return true;
  for (int k = 0; k < 4; ++k)
    if (c[k]->faces != c[0]->faces || c[k]->faces < 0) return false;
  return caster.check_faces && (*caster.check_faces)(c, block);
}

}  // namespace

BlockCorners block_corners(std::vector<RefinePoint>& storage, int block, int width, int height) {
  BlockCorners corners;
  corners.block = block;
  corners.cols = width / block + 1;
  storage.resize(std::size_t(corners.cols) * std::size_t(height / block + 1));
  corners.points = storage.data();
  return corners;
}

bool corners_agree(const RefinePoint* const c[4], float tolerance) {
  for (int k = 0; k < 4; ++k) {
    const float lo = std::min(std::min(c[0]->rgba[k], c[1]->rgba[k]), std::min(c[2]->rgba[k], c[3]->rgba[k]));
    const float hi = std::max(std::max(c[0]->rgba[k], c[1]->rgba[k]), std::max(c[2]->rgba[k], c[3]->rgba[k]));
    // min and max pass over a NaN; the sum does not (a NaN corner would spread over the block).
    const float sum = c[0]->rgba[k] + c[1]->rgba[k] + c[2]->rgba[k] + c[3]->rgba[k];
    if (!(hi - lo <= tolerance) || sum != sum) return false;
  }
  return c[0]->in_box == c[1]->in_box && c[0]->in_box == c[2]->in_box && c[0]->in_box == c[3]->in_box;
}

void cast_block_corners(const Tile& tile, const BlockCorners& corners, const RefineCaster& caster, Image& image,
                        RefineCounts& counts) {
  const int block = corners.block;
  int xs[kRowRays], ys[kRowRays];
  RefinePoint* out[kRowRays];
  int n = 0;
  auto flush = [&] {
    caster.cast(xs, ys, n, out);
    for (int i = 0; i < n; ++i) image.at(xs[i], ys[i]) = out[i]->rgba;
    counts.pixels_cast += std::uint64_t(n);
    n = 0;
  };
  const int bx0 = (tile.x0 + block - 1) / block * block, by0 = (tile.y0 + block - 1) / block * block;
  for (int y = by0; y <= tile.y1; y += block)
    for (int x = bx0; x <= tile.x1; x += block) {
      xs[n] = x;
      ys[n] = y;
      out[n] = &corners.at(x, y);
      if (++n == kRowRays) flush();
    }
  if (n > 0) flush();
}

void refine_tile(const Tile& tile, const PixelRect& bounds, const BlockCorners& corners, float tolerance,
                 const RefineCaster& caster, RefineScratch& st, Image& image, RefineCounts& counts) {
  const int block = corners.block;
  const int tw = tile.x1 - tile.x0 + 1, th = tile.y1 - tile.y0 + 1;
  const int w = tw + 1, h = th + 1;  // with the far column and row
  const std::size_t count = std::size_t(w) * std::size_t(h);
  if (st.points.size() < count) {
    st.points.resize(count);
    st.known.resize(count);
    st.state.resize(count);
  }
  std::fill_n(st.known.begin(), count, std::uint8_t(kNotCast));
  std::fill_n(st.state.begin(), count, std::uint8_t(kToCast));
  st.queue.clear();
  auto at = [&](int x, int y) { return (y - tile.y0) * w + (x - tile.x0); };
  // The block corners of the tile and of its far column and row, cast before the tiles.
  const int bx0 = (tile.x0 + block - 1) / block * block, by0 = (tile.y0 + block - 1) / block * block;
  for (int y = by0; y <= std::min(tile.y1 + 1, bounds.y1); y += block)
    for (int x = bx0; x <= std::min(tile.x1 + 1, bounds.x1); x += block) {
      st.points[std::size_t(at(x, y))] = corners.at(x, y);
      st.known[std::size_t(at(x, y))] = kSeeded;
    }
  auto need = [&](int x, int y) {  // queues a point's ray once
    const int i = at(x, y);
    if (st.known[std::size_t(i)] == kNotCast) {
      st.known[std::size_t(i)] = kQueued;
      st.queue.push_back(i);
    }
  };
  auto cast_queue = [&] {
    for (std::size_t q = 0; q < st.queue.size(); q += kRowRays) {
      const int n = int(std::min<std::size_t>(kRowRays, st.queue.size() - q));
      int xs[kRowRays], ys[kRowRays];
      RefinePoint* out[kRowRays];
      for (int i = 0; i < n; ++i) {
        const int idx = st.queue[q + std::size_t(i)];
        xs[i] = tile.x0 + idx % w;
        ys[i] = tile.y0 + idx / w;
        out[i] = &st.points[std::size_t(idx)];
        st.known[std::size_t(idx)] = kCastDone;
      }
      caster.cast(xs, ys, n, out);
    }
    st.queue.clear();
  };
  // The blocks of the tile that can be refined: inside the tile, far corner inside the bounds.
  const int xlim = std::min(tile.x1 + 1, bounds.x1), ylim = std::min(tile.y1 + 1, bounds.y1);
  std::vector<int>& blocks = st.blocks;
  blocks.clear();
  for (int y = by0; y + block <= ylim; y += block)
    for (int x = bx0; x + block <= xlim; x += block) {
      blocks.push_back(at(x, y));
      for (int yy = y; yy < y + block; ++yy)
        for (int xx = x; xx < x + block; ++xx) st.state[std::size_t(at(xx, yy))] = kUndecided;
    }
  // Decides the block of side s at (x, y): interpolated, else its undecided pixels cast.
  auto decide = [&](int x, int y, int s, bool last_level) {
    const RefinePoint* c[4] = {&st.points[std::size_t(at(x, y))], &st.points[std::size_t(at(x + s, y))],
                               &st.points[std::size_t(at(x, y + s))], &st.points[std::size_t(at(x + s, y + s))]};
    const bool smooth = block_is_smooth(caster, c, PixelRect{x, y, x + s, y + s}, tolerance);
    if (!smooth && !last_level) return false;
    for (int yy = y; yy < y + s; ++yy)
      for (int xx = x; xx < x + s; ++xx) {
        const std::size_t i = std::size_t(at(xx, yy));
        if (st.known[i] || st.state[i] != kUndecided) continue;
        if (!smooth) {
          st.state[i] = kToCast;
          continue;
        }
        // Bilinear, in a form exact where the corners are equal.
        const float u = float(xx - x) / float(s), v = float(yy - y) / float(s);
        const glm::vec4 top = c[0]->rgba + (c[1]->rgba - c[0]->rgba) * u;
        const glm::vec4 bottom = c[2]->rgba + (c[3]->rgba - c[2]->rgba) * u;
        image.at(xx, yy) = top + (bottom - top) * v;
        st.state[i] = kInterpolated;
        ++counts.rays_interpolated;
      }
    return true;
  };
  if (block == 4) {
    std::vector<int>& split = st.split;
    split.clear();
    for (const int b : blocks)
      if (!decide(tile.x0 + b % w, tile.y0 + b / w, 4, false)) split.push_back(b);
    for (const int b : split) {
      const int x = tile.x0 + b % w, y = tile.y0 + b / w;
      need(x + 2, y);
      need(x, y + 2);
      need(x + 2, y + 2);
      need(x + 4, y + 2);
      need(x + 2, y + 4);
    }
    cast_queue();
    for (const int b : split) {
      const int x = tile.x0 + b % w, y = tile.y0 + b / w;
      for (int sy = 0; sy < 4; sy += 2)
        for (int sx = 0; sx < 4; sx += 2) decide(x + sx, y + sy, 2, true);
    }
  } else {
    for (const int b : blocks) decide(tile.x0 + b % w, tile.y0 + b / w, block, true);
  }
  // The rest of the tile's pixels.
  for (int y = tile.y0; y <= tile.y1; ++y)
    for (int x = tile.x0; x <= tile.x1; ++x) {
      const int i = at(x, y);
      if (st.known[std::size_t(i)] == kNotCast && st.state[std::size_t(i)] == kToCast) st.queue.push_back(i);
    }
  cast_queue();
  // Cast pixels of the tile into the image, unless their block was interpolated (a point cast
  // for a neighbouring block's sub-blocks).
  for (int y = tile.y0; y <= tile.y1; ++y)
    for (int x = tile.x0; x <= tile.x1; ++x) {
      const std::size_t i = std::size_t(at(x, y));
      if (st.known[i] != kCastDone || st.state[i] == kInterpolated) continue;
      image.at(x, y) = st.points[i].rgba;
      ++counts.pixels_cast;
    }
}

}  // namespace rvx
