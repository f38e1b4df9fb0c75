#include "render/volume/empty_space.h"

#include "render/timing.h"

#include <algorithm>
#include <cstring>
#include <type_traits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rvx {
namespace {

int bricks_along(int voxels) { return std::max(1, (voxels - 1 + kBrickCells - 1) / kBrickCells); }

// Voxels touched by the cells of brick b along an axis of n voxels: cells [b*4, b*4+3] use
// voxels up to one past the last cell.
void voxel_range(int b, int n, int& first, int& last) {
  first = b * kBrickCells;
  last = std::min(first + kBrickCells, n - 1);
}

// Element-wise lo = min(lo, row), hi = max(hi, row) over n values, 16 bytes at a time. Each
// lane keeps the scalar std::min/std::max semantics (for float: a NaN voxel leaves the bound
// as it was, since _mm_min_ps(v, lo) is v < lo ? v : lo).
template <class T>
void minmax_rows(T* lo, T* hi, const T* row, std::size_t n) {
  std::size_t x = 0;
#if defined(__SSE2__)
  constexpr std::size_t lanes = 16 / sizeof(T);
  for (; x + lanes <= n; x += lanes) {
    if constexpr (std::is_same_v<T, float>) {
      const __m128 v = _mm_loadu_ps(row + x);
      _mm_storeu_ps(lo + x, _mm_min_ps(v, _mm_loadu_ps(lo + x)));
      _mm_storeu_ps(hi + x, _mm_max_ps(v, _mm_loadu_ps(hi + x)));
    } else {
      auto load = [](const T* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); };
      auto store = [](T* p, __m128i v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); };
      const __m128i v = load(row + x);
      if constexpr (std::is_same_v<T, std::uint8_t>) {
        store(lo + x, _mm_min_epu8(v, load(lo + x)));
        store(hi + x, _mm_max_epu8(v, load(hi + x)));
      } else if constexpr (std::is_same_v<T, std::int16_t>) {
        store(lo + x, _mm_min_epi16(v, load(lo + x)));
        store(hi + x, _mm_max_epi16(v, load(hi + x)));
      } else {  // uint16: ordered as int16 after flipping the sign bit (SSE2 has no unsigned 16-bit min)
        const __m128i flip = _mm_set1_epi16(std::int16_t(0x8000));
        const __m128i s = _mm_xor_si128(v, flip);
        store(lo + x, _mm_xor_si128(_mm_min_epi16(s, _mm_xor_si128(load(lo + x), flip)), flip));
        store(hi + x, _mm_xor_si128(_mm_max_epi16(s, _mm_xor_si128(load(hi + x), flip)), flip));
      }
    }
  }
#endif
  for (; x < n; ++x) {
    lo[x] = std::min(lo[x], row[x]);
    hi[x] = std::max(hi[x], row[x]);
  }
}

// The intensity range of every brick, one slab of bricks (4 voxel layers plus the shared one) at
// a time, in parallel over slabs: each voxel row of the slab is folded element-wise into the
// running range of the one or two brick rows whose cells touch it (SIMD, one pass over the
// voxels), then each brick takes the range of its 5 columns of those rows.
template <class T>
void brick_ranges(const std::vector<T>& voxels, const glm::ivec3& n, const glm::ivec3& count, std::vector<float>& lo_out,
                  std::vector<float>& hi_out) {
  const std::size_t nx = std::size_t(n.x);
  tbb::parallel_for(tbb::blocked_range<int>(0, count.z, 1), [&](const tbb::blocked_range<int>& slabs) {
    std::vector<T> lo(std::size_t(count.y) * nx), hi(lo.size());
    for (int bz = slabs.begin(); bz != slabs.end(); ++bz) {
      std::fill(lo.begin(), lo.end(), std::numeric_limits<T>::max());
      std::fill(hi.begin(), hi.end(), std::numeric_limits<T>::lowest());
      int k0, k1;
      voxel_range(bz, n.z, k0, k1);
      for (int k = k0; k <= k1; ++k)
        for (int j = 0; j < n.y; ++j) {
          const T* row = voxels.data() + (std::size_t(k) * std::size_t(n.y) + std::size_t(j)) * nx;
          const int by = j >> kBrickShift;
          if (by < count.y) minmax_rows(lo.data() + std::size_t(by) * nx, hi.data() + std::size_t(by) * nx, row, nx);
          if (by > 0 && (j & (kBrickCells - 1)) == 0)  // also the last voxel row of the brick row before
            minmax_rows(lo.data() + std::size_t(by - 1) * nx, hi.data() + std::size_t(by - 1) * nx, row, nx);
        }
      for (int by = 0; by < count.y; ++by) {
        const T* l = lo.data() + std::size_t(by) * nx;
        const T* h = hi.data() + std::size_t(by) * nx;
        for (int bx = 0; bx < count.x; ++bx) {
          int i0, i1;
          voxel_range(bx, n.x, i0, i1);
          T a = l[i0], b = h[i0];
          for (int i = i0 + 1; i <= i1; ++i) {
            a = std::min(a, l[i]);
            b = std::max(b, h[i]);
          }
          const std::size_t out = (std::size_t(bz) * std::size_t(count.y) + std::size_t(by)) * std::size_t(count.x) +
                                  std::size_t(bx);
          lo_out[out] = float(a);
          hi_out[out] = float(b);
        }
      }
    }
  });
}

// The labels present in each brick (CSR), in parallel over slabs of bricks.
void brick_labels(const LabelVolume& labels, const glm::ivec3& n, const glm::ivec3& count, MinMaxBricks& out) {
  const std::size_t bricks = out.brick_count();
  std::vector<std::vector<Label>> per_brick(bricks);
  const VolumeGeometry& g = labels.geometry;
  tbb::parallel_for(0, count.z, [&](int bz) {
    std::vector<Label> seen;
    for (int by = 0; by < count.y; ++by)
      for (int bx = 0; bx < count.x; ++bx) {
        int i0, i1, j0, j1, k0, k1;
        voxel_range(bx, n.x, i0, i1);
        voxel_range(by, n.y, j0, j1);
        voxel_range(bz, n.z, k0, k1);
        seen.clear();
        Label last = 0;
        bool any = false;
        for (int k = k0; k <= k1; ++k)
          for (int j = j0; j <= j1; ++j) {
            const std::size_t row = g.linear_index(0, j, k);
            for (int i = i0; i <= i1; ++i) {
              const Label l = labels.labels[row + std::size_t(i)];
              if (any && l == last) continue;
              any = true;
              last = l;
              if (std::find(seen.begin(), seen.end(), l) == seen.end()) seen.push_back(l);
            }
          }
        per_brick[(std::size_t(bz) * count.y + std::size_t(by)) * count.x + std::size_t(bx)] = seen;
      }
  });
  out.label_begin.assign(bricks + 1, 0);
  for (std::size_t b = 0; b < bricks; ++b)
    out.label_begin[b + 1] = out.label_begin[b] + std::uint32_t(per_brick[b].size());
  out.label_values.reserve(out.label_begin.back());
  for (const auto& s : per_brick) out.label_values.insert(out.label_values.end(), s.begin(), s.end());
}

// Chessboard distance to the nearest occupied brick, capped at 255, by repeated dilation of the
// occupied set with the 3x3x3 cube: a brick first reached by the r-th dilation lies at distance
// r. The cube is separable (one brick along x, then y, then z), and the set is kept as bits, 64
// bricks of a row per word, so one dilation costs a few operations per 64 bricks.
void fill_distance(EmptySpaceMap& m) {
  const glm::ivec3 c = m.count;
  const std::size_t words = (std::size_t(c.x) + 63) / 64, rows = std::size_t(c.y) * std::size_t(c.z);
  const std::uint64_t last_mask = c.x % 64 ? (std::uint64_t(1) << (c.x % 64)) - 1 : ~std::uint64_t(0);
  std::vector<std::uint64_t> covered(words * rows, 0), grown(covered.size()), tmp(covered.size());
  m.distance.assign(m.occupied.size(), 255);
  std::size_t remaining = m.occupied.size();
  for (std::size_t r = 0; r < rows; ++r)
    for (int x = 0; x < c.x; ++x) {
      const std::size_t b = r * std::size_t(c.x) + std::size_t(x);
      if (!m.occupied[b]) continue;
      covered[r * words + std::size_t(x) / 64] |= std::uint64_t(1) << (x % 64);
      m.distance[b] = 0;
      --remaining;
    }
  if (remaining == m.occupied.size()) return;  // nothing occupied: every distance saturates
  for (int dist = 1; dist < 255 && remaining > 0; ++dist) {
    // Along x: each bit and its two neighbours in the row (carries across words).
    for (std::size_t r = 0; r < rows; ++r) {
      const std::uint64_t* w = covered.data() + r * words;
      std::uint64_t* o = tmp.data() + r * words;
      for (std::size_t i = 0; i < words; ++i) {
        std::uint64_t v = w[i] | (w[i] << 1) | (w[i] >> 1);
        if (i > 0) v |= w[i - 1] >> 63;
        if (i + 1 < words) v |= w[i + 1] << 63;
        o[i] = i + 1 == words ? v & last_mask : v;
      }
    }
    // Along y, then z: each row and its neighbouring rows.
    auto along = [&](const std::vector<std::uint64_t>& in, std::vector<std::uint64_t>& out, int axis) {
      for (int z = 0; z < c.z; ++z)
        for (int y = 0; y < c.y; ++y) {
          const std::size_t r = std::size_t(z) * std::size_t(c.y) + std::size_t(y);
          const bool has_lo = axis == 1 ? y > 0 : z > 0;
          const bool has_hi = axis == 1 ? y + 1 < c.y : z + 1 < c.z;
          const std::size_t step = axis == 1 ? 1 : std::size_t(c.y);
          for (std::size_t i = 0; i < words; ++i) {
            std::uint64_t v = in[r * words + i];
            if (has_lo) v |= in[(r - step) * words + i];
            if (has_hi) v |= in[(r + step) * words + i];
            out[r * words + i] = v;
          }
        }
    };
    along(tmp, grown, 1);
    along(grown, tmp, 2);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t i = 0; i < words; ++i) {
        std::uint64_t fresh = tmp[r * words + i] & ~covered[r * words + i];
        while (fresh) {
          const int bit = __builtin_ctzll(fresh);
          fresh &= fresh - 1;
          m.distance[r * std::size_t(c.x) + i * 64 + std::size_t(bit)] = std::uint8_t(dist);
          --remaining;
        }
      }
    covered.swap(tmp);
  }
}

}  // namespace

MinMaxBricks build_minmax_bricks(const Volume& volume, const LabelVolume* labels) {
  MinMaxBricks out;
  const glm::ivec3 n = volume.geometry.dims;
  out.dims = n;
  out.count = {bricks_along(n.x), bricks_along(n.y), bricks_along(n.z)};
  const std::size_t bricks = std::size_t(out.count.x) * out.count.y * out.count.z;
  out.lo.resize(bricks);
  out.hi.resize(bricks);
  out.voxels = std::visit([](const auto& v) -> const void* { return v.data(); }, volume.voxels);
  out.labels = labels ? labels->labels.data() : nullptr;
  std::visit([&](const auto& voxels) { brick_ranges(voxels, n, out.count, out.lo, out.hi); }, volume.voxels);
  if (labels) brick_labels(*labels, n, out.count, out);
  return out;
}

namespace {

// Occupancy from a per-brick visibility rule, then the distances the ray jumps use.
template <class Visible>
EmptySpaceMap classify_bricks_by(const MinMaxBricks& bricks, Visible visible) {
  EmptySpaceMap m;
  m.count = bricks.count;
  m.occupied.resize(bricks.brick_count());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, bricks.brick_count(), 16384),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t b = r.begin(); b != r.end(); ++b) m.occupied[b] = visible(b);
                    });
  m.empty_bricks = std::size_t(std::count(m.occupied.begin(), m.occupied.end(), 0));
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
  last_bricks_ms = last_map_ms = 0.0;
  if (bricks_.voxels != voxels || bricks_.labels != label_data || bricks_.dims != volume.geometry.dims ||
      bricks_.fingerprint != fingerprint || bricks_.brick_count() == 0) {
    const auto start = Clock::now();
    bricks_ = build_minmax_bricks(volume, labels);
    last_bricks_ms = ms_since(start);
    bricks_.fingerprint = fingerprint;
    ++brick_builds;
    have_map_ = false;
  }
  const std::uint64_t key = label_classes ? label_classes->transparency_key() ^ 0x9e3779b97f4a7c15ull
                                          : lut.transparency_key();
  if (!have_map_ || key != key_) {
    const auto start = Clock::now();
    map_ = label_classes ? classify_bricks(bricks_, *label_classes) : classify_bricks(bricks_, lut);
    last_map_ms = ms_since(start);
    key_ = key;
    have_map_ = true;
    ++map_builds;
  }
  return map_;
}

}  // namespace rvx
