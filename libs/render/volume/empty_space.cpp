#include "render/volume/empty_space.h"

#include <cstring>

#include <tbb/parallel_for.h>

#include <algorithm>

namespace rvx {
namespace {

int bricks_along(int voxels) { return std::max(1, (voxels - 1 + kBrickCells - 1) / kBrickCells); }

// Voxels touched by the cells of brick b along an axis of n voxels: cells [b*8, b*8+7] use
// voxels up to one past the last cell.
void voxel_range(int b, int n, int& first, int& last) {
  first = b * kBrickCells;
  last = std::min(first + kBrickCells, n - 1);
}

// Multi-source breadth-first search over the 26-neighbourhood: chessboard distance to the
// nearest occupied brick.
void fill_distance(EmptySpaceMap& m) {
  const std::size_t n = m.occupied.size();
  m.distance.assign(n, 255);
  std::vector<std::size_t> frontier, next;
  for (std::size_t b = 0; b < n; ++b)
    if (m.occupied[b]) {
      m.distance[b] = 0;
      frontier.push_back(b);
    }
  const glm::ivec3 c = m.count;
  for (int dist = 1; dist < 255 && !frontier.empty(); ++dist) {
    next.clear();
    for (std::size_t b : frontier) {
      const int x = int(b % std::size_t(c.x)), y = int((b / std::size_t(c.x)) % std::size_t(c.y)),
                z = int(b / (std::size_t(c.x) * std::size_t(c.y)));
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int X = x + dx, Y = y + dy, Z = z + dz;
            if (X < 0 || Y < 0 || Z < 0 || X >= c.x || Y >= c.y || Z >= c.z) continue;
            const std::size_t nb = (std::size_t(Z) * std::size_t(c.y) + std::size_t(Y)) * std::size_t(c.x) + std::size_t(X);
            if (m.distance[nb] != 255) continue;
            m.distance[nb] = std::uint8_t(dist);
            next.push_back(nb);
          }
    }
    frontier.swap(next);
  }
}

}  // namespace

MinMaxBricks build_minmax_bricks(const Volume& volume, const LabelVolume* labels) {
  MinMaxBricks out;
  const glm::ivec3 n = volume.geometry.dims;
  out.dims = n;
  out.count = {bricks_along(n.x), bricks_along(n.y), bricks_along(n.z)};
  const std::size_t bricks = std::size_t(out.count.x) * out.count.y * out.count.z;
  out.lo.assign(bricks, 0.f);
  out.hi.assign(bricks, 0.f);
  out.voxels = std::visit([](const auto& v) -> const void* { return v.data(); }, volume.voxels);
  out.labels = labels ? labels->labels.data() : nullptr;
  std::vector<std::vector<Label>> brick_labels(labels ? bricks : 0);
  const VolumeGeometry& g = volume.geometry;
  std::visit(
      [&](const auto& voxels) {
        tbb::parallel_for(0, out.count.z, [&](int bz) {
          std::vector<Label> seen;
          for (int by = 0; by < out.count.y; ++by)
            for (int bx = 0; bx < out.count.x; ++bx) {
              int i0, i1, j0, j1, k0, k1;
              voxel_range(bx, n.x, i0, i1);
              voxel_range(by, n.y, j0, j1);
              voxel_range(bz, n.z, k0, k1);
              float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
              seen.clear();
              Label last = 0;
              bool any = false;
              for (int k = k0; k <= k1; ++k)
                for (int j = j0; j <= j1; ++j) {
                  const std::size_t row = g.linear_index(0, j, k);
                  for (int i = i0; i <= i1; ++i) {
                    const float v = float(voxels[row + std::size_t(i)]);
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                    if (labels) {
                      const Label l = labels->labels[row + std::size_t(i)];
                      if (any && l == last) continue;
                      any = true;
                      last = l;
                      if (std::find(seen.begin(), seen.end(), l) == seen.end()) seen.push_back(l);
                    }
                  }
                }
              const std::size_t b = (std::size_t(bz) * out.count.y + std::size_t(by)) * out.count.x + std::size_t(bx);
              out.lo[b] = lo;
              out.hi[b] = hi;
              if (labels) brick_labels[b] = seen;
            }
        });
      },
      volume.voxels);
  if (labels) {
    out.label_begin.assign(bricks + 1, 0);
    for (std::size_t b = 0; b < bricks; ++b)
      out.label_begin[b + 1] = out.label_begin[b] + std::uint32_t(brick_labels[b].size());
    out.label_values.reserve(out.label_begin.back());
    for (const auto& s : brick_labels) out.label_values.insert(out.label_values.end(), s.begin(), s.end());
  }
  return out;
}

namespace {

// Occupancy from a per-brick visibility rule, then the distances the ray jumps use.
template <class Visible>
EmptySpaceMap classify_bricks_by(const MinMaxBricks& bricks, Visible visible) {
  EmptySpaceMap m;
  m.count = bricks.count;
  m.occupied.resize(bricks.brick_count());
  for (std::size_t b = 0; b < bricks.brick_count(); ++b) {
    m.occupied[b] = visible(b);
    m.empty_bricks += !m.occupied[b];
  }
  fill_distance(m);
  return m;
}

}  // namespace

EmptySpaceMap classify_bricks(const MinMaxBricks& bricks, const ClassificationLut& lut) {
  return classify_bricks_by(bricks, [&](std::size_t b) { return !lut.transparent(bricks.lo[b], bricks.hi[b]); });
}

EmptySpaceMap classify_bricks(const MinMaxBricks& bricks, const LabelClassification& labels) {
  return classify_bricks_by(bricks, [&](std::size_t b) {
    for (std::uint32_t i = bricks.label_begin[b]; i < bricks.label_begin[b + 1]; ++i)
      if (!labels.transparent(bricks.label_values[i], bricks.lo[b], bricks.hi[b])) return true;
    return false;
  });
}

std::uint64_t volume_fingerprint(const Volume& volume, const LabelVolume* labels) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint64_t x) { h = (h ^ x) * 1099511628211ull; };
  auto sample = [&](const auto& values) {
    using T = typename std::decay_t<decltype(values)>::value_type;
    const std::size_t n = values.size();
    mix(n);
    mix(sizeof(T));
    const std::size_t count = std::min<std::size_t>(n, 4096);
    for (std::size_t i = 0; i < count; ++i) {
      const T v = values[i * n / count];
      std::uint64_t bits = 0;
      std::memcpy(&bits, &v, sizeof(T));
      mix(bits);
    }
  };
  mix(volume.voxels.index());
  std::visit(sample, volume.voxels);
  if (labels) sample(labels->labels);
  return h;
}

const EmptySpaceMap& EmptySpaceCache::get(const Volume& volume, const LabelVolume* labels,
                                          const ClassificationLut& lut,
                                          const LabelClassification* label_classes) {
  const void* voxels = std::visit([](const auto& v) -> const void* { return v.data(); }, volume.voxels);
  const void* label_data = labels ? labels->labels.data() : nullptr;
  const std::uint64_t fingerprint = volume_fingerprint(volume, labels);
  if (bricks_.voxels != voxels || bricks_.labels != label_data || bricks_.dims != volume.geometry.dims ||
      bricks_.fingerprint != fingerprint || bricks_.brick_count() == 0) {
    bricks_ = build_minmax_bricks(volume, labels);
    bricks_.fingerprint = fingerprint;
    ++brick_builds;
    have_map_ = false;
  }
  const std::uint64_t key = label_classes ? label_classes->transparency_key() ^ 0x9e3779b97f4a7c15ull
                                          : lut.transparency_key();
  if (!have_map_ || key != key_) {
    map_ = label_classes ? classify_bricks(bricks_, *label_classes) : classify_bricks(bricks_, lut);
    key_ = key;
    have_map_ = true;
    ++map_builds;
  }
  return map_;
}

}  // namespace rvx
