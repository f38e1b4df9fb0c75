#include "render/surface/viewport_grid.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

namespace rvx {

namespace {

int cell_size_from_sums(const FaceRectSums& sums, int width, int height) {
  const int longest = std::max(width, height);
  if (sums.n == 0) return longest;
  const double n = double(sums.n);
  // Mean rectangle size, summed rectangle area and the objects' projected area (the pixels
  // inside the union bounding rectangle of all face rectangles: the rays that can meet a face).
  const double w = double(sums.w) / n, h = double(sums.h) / n;
  const double object_area = double(sums.all.x1 - sums.all.x0 + 1) * double(sums.all.y1 - sums.all.y0 + 1);
  const double depth = double(sums.area) / object_area;  // rectangles over a pixel, on average
  // Frame cost of cell side c: every ray over the objects scans its cell's list, which holds the
  // rectangles overlapping the cell, about depth * (w + c)(h + c) / (w h); building the lists
  // inserts each rectangle into (1 + w / c)(1 + h / c) cells, each insertion costing
  // kInsertPerTest pixel-rectangle tests (measured on this caster).
  auto cost = [&](double c) {
    return object_area * depth * (w + c) * (h + c) / (w * h) +
           kInsertPerTest * n * (1.0 + w / c) * (1.0 + h / c);
  };
  int best = 1;
  for (int c = 2; c <= longest; ++c) {
    if (cost(c) < cost(best)) best = c;
    if (double(c) > 4.0 * std::max(w, h) + 8.0) break;  // the cost only grows beyond
  }
  return best;
}

}  // namespace

int cell_size_heuristic(const std::vector<FaceRect>& rects, int width, int height) {
  FaceRectSums sums;
  for (const FaceRect& r : rects) sums.add(r);
  return cell_size_from_sums(sums, width, height);
}

void ViewportGrid::prepare(const PreparedFaces& faces, const View& view, int cells_requested) {
  faces_ = &faces;
  width_ = std::max(view.width, 1);
  height_ = std::max(view.height, 1);
  const FaceRectProjector projector(view, faces, projected_);

  // The faces are cut into fixed chunks, one task each. A chunk keeps its faces with a non-empty
  // rectangle (written branch-free, compacted at the front of its slice of live_) and counts
  // per cell of its own: no atomics, no cache lines shared between threads, and at a million
  // faces the later passes skip the half of the faces whose rectangle holds no pixel centre.
  // Chunk c's entries in a cell follow chunk c - 1's, so every cell lists its faces in face
  // order however many chunks there are. Four chunks per thread, so that a thread the
  // (shared) machine holds back does not leave the others waiting at each pass.
  const std::size_t nfaces = faces.size();
  const std::size_t chunks =
      std::clamp<std::size_t>(nfaces / 8192, 1, 4 * std::size_t(std::max(1, tbb::this_task_arena::max_concurrency())));
  auto chunk_begin = [&](std::size_t c) { return c * nfaces / chunks; };
  live_.resize(nfaces + 1);  // + 1: the branch-free store past the last live entry
  live_count_.assign(chunks, 0);
  std::vector<FaceRectSums> sums(chunks);
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
    LiveFace* out = live_.data() + chunk_begin(c);
    std::size_t n = 0;
    FaceRectSums s;
    // A copy of its own: the stores through `out` could alias a shared projector, and the
    // compiler would reload its constants for every face (docs/measurements.md).
    const FaceRectProjector proj = projector;
    for (std::size_t f = chunk_begin(c), end = chunk_begin(c + 1); f != end; ++f) {
      out[n].face = std::uint32_t(f);
      n += proj.store_rect(f, &out[n].rect);
    }
    for (std::size_t i = 0; i < n; ++i) s.add(out[i].rect);
    live_count_[c] = n;
    sums[c] = s;
  });
  FaceRectSums all;
  for (const auto& s : sums) all.merge(s);

  if (cells_requested > 0) {
    // cols x rows as near the requested count as square-ish cells allow (1024 on 360 x 360:
    // 32 x 32 cells of 11.25 px, as the paper's).
    cols_ = std::clamp(int(std::lround(std::sqrt(double(cells_requested) * width_ / height_))), 1, width_);
    rows_ = std::clamp(int(std::lround(double(cells_requested) / cols_)), 1, height_);
  } else {
    const int side = cell_size_from_sums(all, view.width, view.height);
    cols_ = (width_ + side - 1) / side;
    rows_ = (height_ + side - 1) / side;
  }
  col_of_x_.resize(std::size_t(width_));
  row_of_y_.resize(std::size_t(height_));
  for (int x = 0; x < width_; ++x) col_of_x_[std::size_t(x)] = int(std::int64_t(x) * cols_ / width_);
  for (int y = 0; y < height_; ++y) row_of_y_[std::size_t(y)] = int(std::int64_t(y) * rows_ / height_);

  // Count, prefix-sum, fill.
  const std::size_t ncells = cell_count();
  const int cols = cols_;
  auto for_cells = [&](const FaceRect& r, auto&& fn) {
    const int cx0 = cell_col(r.x0), cx1 = cell_col(r.x1);
    for (int cy = cell_row(r.y0), cy1 = cell_row(r.y1); cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx) fn(std::size_t(cy) * std::size_t(cols) + std::size_t(cx));
  };
  chunk_cursor_.assign(chunks * ncells, 0);
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
    std::uint32_t* counts = chunk_cursor_.data() + c * ncells;
    const LiveFace* e = live_.data() + chunk_begin(c);
    for (const LiveFace* last = e + live_count_[c]; e != last; ++e)
      for_cells(e->rect, [&](std::size_t cell) { ++counts[cell]; });
  });
  cell_start_.resize(ncells + 1);
  std::uint32_t total = 0;
  for (std::size_t cell = 0; cell < ncells; ++cell) {
    cell_start_[cell] = total;
    for (std::size_t c = 0; c < chunks; ++c) {
      std::uint32_t& slot = chunk_cursor_[c * ncells + cell];
      const std::uint32_t n = slot;
      slot = total;  // from here on: chunk c's write cursor in this cell
      total += n;
    }
  }
  cell_start_[ncells] = total;
  entries_.resize(total);
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
    std::uint32_t* cursor = chunk_cursor_.data() + c * ncells;
    const LiveFace* e = live_.data() + chunk_begin(c);
    for (const LiveFace* last = e + live_count_[c]; e != last; ++e) {
      const Entry entry(e->rect, e->face);
      for_cells(e->rect, [&](std::size_t cell) { entries_[cursor[cell]++] = entry; });
    }
  });
}

int ViewportGrid::faces_overlapping(const PixelRect& r, std::uint32_t* out, int cap) const {
  int n = 0;
  const int c0 = col_of_x_[std::size_t(r.x0)], c1 = col_of_x_[std::size_t(r.x1)];
  const int w0 = row_of_y_[std::size_t(r.y0)], w1 = row_of_y_[std::size_t(r.y1)];
  for (int row = w0; row <= w1; ++row)
    for (int col = c0; col <= c1; ++col) {
      const std::size_t cell = std::size_t(row) * std::size_t(cols_) + std::size_t(col);
      for (std::uint32_t k = cell_start_[cell]; k != cell_start_[cell + 1]; ++k) {
        const Entry& e = entries_[k];
        if (e.x0 > r.x1 || -int(e.neg_x1) < r.x0 || e.y0 > r.y1 || -int(e.neg_y1) < r.y0) continue;
        bool seen = false;  // a face is listed in every cell its rectangle overlaps
        for (int i = 0; i < n && !seen; ++i) seen = out[i] == e.face;
        if (seen) continue;
        if (n == cap) return -1;
        out[n++] = e.face;
      }
    }
  return n;
}

}  // namespace rvx
