#include "render/volume/empty_space.h"

#include "render/timing.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstring>
#include <type_traits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rvx {
namespace {

// The intensity range of every brick, in parallel over slabs of bricks (brick_row_ranges: one
// pass over the voxel rows a row of bricks touches).
//
// row_done(brick row index bz * count.y + by, its first brick) runs after each row of bricks,
// while its ranges are in cache (see build_bricks_and_classify).
template <class T, class RowDone>
void brick_ranges(const std::vector<T>& voxels, const glm::ivec3& n, const glm::ivec3& count, std::vector<T>& lo_out,
                  std::vector<T>& hi_out, RowDone row_done) {
  const std::size_t nx = std::size_t(n.x);
  tbb::parallel_for(tbb::blocked_range<int>(0, count.z, 1), [&](const tbb::blocked_range<int>& slabs) {
    std::vector<T> lo(nx), hi(nx);
    for (int bz = slabs.begin(); bz != slabs.end(); ++bz)
      for (int by = 0; by < count.y; ++by) {
        const std::size_t out = (std::size_t(bz) * std::size_t(count.y) + std::size_t(by)) * std::size_t(count.x);
        brick_row_ranges(voxels.data(), n, count, bz, by, lo.data(), hi.data(), lo_out.data() + out, hi_out.data() + out);
        row_done(std::size_t(bz) * std::size_t(count.y) + std::size_t(by), out);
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
        brick_voxel_range(bx, n.x, i0, i1);
        brick_voxel_range(by, n.y, j0, j1);
        brick_voxel_range(bz, n.z, k0, k1);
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

// out[x] = the least of rows[0..n)[x] for x < cx (n >= 1): the rows a distance pass folds
// before it looks at x's neighbours.
void min_of_rows(const std::uint8_t* const* rows, int n, std::size_t cx, std::uint8_t* out) {
  std::size_t x = 0;
#if defined(__SSE2__)
  for (; x + 16 <= cx; x += 16) {
    __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(rows[0] + x));
    for (int i = 1; i < n; ++i) a = _mm_min_epu8(a, _mm_loadu_si128(reinterpret_cast<const __m128i*>(rows[i] + x)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + x), a);
  }
#endif
  for (; x < cx; ++x) {
    std::uint8_t a = rows[0][x];
    for (int i = 1; i < n; ++i) a = std::min(a, rows[i][x]);
    out[x] = a;
  }
}

// The in-row steps of the chamfer passes: row[x] = min(row[x], row[x - 1] + 1) from left to
// right (forward) or min(row[x], row[x + 1] + 1) from right to left, that is row[x] = the least
// row[x'] + |x - x'| over x' on the side already done. Eight bricks at a time as a running
// minimum of row[x'] -/+ x' in 16-bit lanes (rows up to 30,000 bricks; longer ones scalar).
void scan_forward(std::uint8_t* row, std::size_t n) {
  std::size_t x = 1;
  int carry = n ? int(row[0]) : 0;  // min over x' < x of row[x'] - x', plus x - 1 ... as row[x-1]
#if defined(__SSE2__)
  if (n <= 30000) {
    // s = row - index, prefix minimum, + index.
    const __m128i lanes = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7), zero = _mm_setzero_si128();
    const __m128i inf1 = _mm_setr_epi16(0x7fff, 0, 0, 0, 0, 0, 0, 0), inf2 = _mm_setr_epi16(0x7fff, 0x7fff, 0, 0, 0, 0, 0, 0);
    const __m128i inf4 = _mm_setr_epi16(0x7fff, 0x7fff, 0x7fff, 0x7fff, 0, 0, 0, 0);
    __m128i run = _mm_set1_epi16(std::int16_t(row[0]));  // min of row[x'] - x' so far (x' = 0)
    for (x = 1; x + 8 <= n; x += 8) {
      const __m128i index = _mm_add_epi16(lanes, _mm_set1_epi16(std::int16_t(x)));
      __m128i v = _mm_sub_epi16(_mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + x)), zero), index);
      v = _mm_min_epi16(v, _mm_or_si128(_mm_slli_si128(v, 2), inf1));
      v = _mm_min_epi16(v, _mm_or_si128(_mm_slli_si128(v, 4), inf2));
      v = _mm_min_epi16(v, _mm_or_si128(_mm_slli_si128(v, 8), inf4));
      v = _mm_min_epi16(v, run);
      run = _mm_unpackhi_epi64(_mm_shufflehi_epi16(v, 0xff), _mm_shufflehi_epi16(v, 0xff));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(row + x), _mm_packus_epi16(_mm_add_epi16(v, index), zero));
    }
    if (x > 1) carry = int(row[x - 1]);
  }
#endif
  for (; x < n; ++x) carry = row[x] = std::uint8_t(std::min(int(row[x]), carry + 1));
}

void scan_backward(std::uint8_t* row, std::size_t n) {
  if (n < 2) return;
  std::size_t end = n - 1;  // row[end] is done; next: end - 1, down to 0
  int carry = int(row[end]);
#if defined(__SSE2__)
  if (n <= 30000) {
    // t = row + index, suffix minimum, - index.
    const __m128i lanes = _mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7), zero = _mm_setzero_si128();
    const __m128i inf1 = _mm_setr_epi16(0, 0, 0, 0, 0, 0, 0, 0x7fff), inf2 = _mm_setr_epi16(0, 0, 0, 0, 0, 0, 0x7fff, 0x7fff);
    const __m128i inf4 = _mm_setr_epi16(0, 0, 0, 0, 0x7fff, 0x7fff, 0x7fff, 0x7fff);
    __m128i run = _mm_set1_epi16(std::int16_t(int(row[end]) + int(end)));
    while (end >= 8) {
      const std::size_t x = end - 8;  // bricks x .. x + 7
      const __m128i index = _mm_add_epi16(lanes, _mm_set1_epi16(std::int16_t(x)));
      __m128i v = _mm_add_epi16(_mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(row + x)), zero), index);
      v = _mm_min_epi16(v, _mm_or_si128(_mm_srli_si128(v, 2), inf1));
      v = _mm_min_epi16(v, _mm_or_si128(_mm_srli_si128(v, 4), inf2));
      v = _mm_min_epi16(v, _mm_or_si128(_mm_srli_si128(v, 8), inf4));
      v = _mm_min_epi16(v, run);
      run = _mm_unpacklo_epi64(_mm_shufflelo_epi16(v, 0), _mm_shufflelo_epi16(v, 0));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(row + x), _mm_packus_epi16(_mm_sub_epi16(v, index), zero));
      end = x;
    }
    carry = int(row[end]);
  }
#endif
  while (end-- > 0) carry = row[end] = std::uint8_t(std::min(int(row[end]), carry + 1));
}

// Occupancy as bytes from the bits (row r of bricks at words [r * words, (r + 1) * words)):
// 0 occupied, 255 empty; where both distance passes start.
std::vector<std::uint8_t> occupancy_bytes(const glm::ivec3& c, const std::vector<std::uint64_t>& covered, std::size_t words) {
  const std::size_t cx = std::size_t(c.x), rows = std::size_t(c.y) * std::size_t(c.z);
  std::vector<std::uint8_t> d(cx * rows, 255);
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t i = 0; i < words; ++i)
      for (std::uint64_t bits = covered[r * words + i]; bits; bits &= bits - 1)
        d[r * cx + i * 64 + std::size_t(__builtin_ctzll(bits))] = 0;
  return d;
}

// Chessboard distance to the nearest occupied brick, capped at 255: a two-pass chamfer transform
// with the 3x3x3 cube of unit steps. The chessboard distance is the length of the shortest path
// of such steps; a shortest path can take its steps towards earlier bricks (in storage order)
// first and the others after, so a forward pass (each brick from its 13 neighbours before it)
// and a backward pass (from the 13 after it) give it exactly. Per row, the neighbours in the
// rows before (up to 4 rows: 3 columns each) are folded 16 bricks at a time; the one before in
// the same row is a sequential scan. Distances saturate at 255.
// In place on m.distance, the occupancy bytes (some brick occupied).
void chamfer_distance(EmptySpaceMap& m) {
  const glm::ivec3 c = m.count;
  const std::size_t cx = std::size_t(c.x);
  // v: the rows' column minima, with one 255 either side so that x - 1 and x + 1 always exist.
  std::vector<std::uint8_t> v(cx + 2, 255);
  auto pass = [&](bool forward) {
    const int dir = forward ? -1 : 1;  // towards the neighbours already done
    for (int step = 0; step < c.z * c.y; ++step) {
      const int row_index = forward ? step : c.z * c.y - 1 - step;
      const int z = row_index / c.y, y = row_index % c.y;
      std::uint8_t* row = m.distance.data() + std::size_t(row_index) * cx;
      const std::uint8_t* before[4];
      int nb = 0;
      const int zn = z + dir, yn = y + dir;
      if (zn >= 0 && zn < c.z)
        for (int dy = -1; dy <= 1; ++dy)
          if (y + dy >= 0 && y + dy < c.y)
            before[nb++] = m.distance.data() + (std::size_t(zn) * std::size_t(c.y) + std::size_t(y + dy)) * cx;
      if (yn >= 0 && yn < c.y) before[nb++] = m.distance.data() + (std::size_t(z) * std::size_t(c.y) + std::size_t(yn)) * cx;
      if (nb > 0) {
        std::uint8_t* vm = v.data() + 1;
        min_of_rows(before, nb, cx, vm);
        std::size_t x = 0;
#if defined(__SSE2__)
        const __m128i one = _mm_set1_epi8(1);
        for (; x + 16 <= cx; x += 16) {
          const std::uint8_t* w = v.data() + x;  // vm[x - 1], indexed from v (no pointer below vm's base index)
          const __m128i h = _mm_min_epu8(_mm_min_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(w)),
                                                      _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + 1))),
                                         _mm_loadu_si128(reinterpret_cast<const __m128i*>(w + 2)));
          __m128i* out = reinterpret_cast<__m128i*>(row + x);
          _mm_storeu_si128(out, _mm_min_epu8(_mm_loadu_si128(out), _mm_adds_epu8(h, one)));
        }
#endif
        for (; x < cx; ++x) {
          const int h = std::min({v[x], v[x + 1], v[x + 2]});  // vm[x - 1], vm[x], vm[x + 1]: x - 1 wraps at 0
          row[x] = std::uint8_t(std::min(int(row[x]), std::min(h + 1, 255)));
        }
      }
      if (forward) scan_forward(row, cx);
      else scan_backward(row, cx);
    }
  };
  pass(true);
  pass(false);
}

}  // namespace

// One pass from the octant's far corner (storage order reversed on the axes the octant goes up):
// a brick's distance is 0 when occupied, else 1 + the least of its (up to) 7 neighbours ahead,
// b + e with e in {0, sign}^3 less 0. A shortest chessboard path to an occupied brick ahead
// stays ahead (each step one of these), so this is the distance of the definition. Per row, the
// 3 rows ahead (y, z, both) are folded 16 bricks at a time, then x's neighbour (x + sign,
// in the folded rows and in the row itself) as in fill_distance.
namespace {

// The pass of octant_distances in place on the occupancy bytes `out` (some brick occupied).
void octant_pass(std::vector<std::uint8_t>& out, const glm::ivec3& c, int octant) {
  const std::size_t cx = std::size_t(c.x);
  const bool up_x = octant & 1, up_y = octant & 2, up_z = octant & 4;
  // v: the folded rows, with a 255 either side so that x - 1 and x + 1 always exist.
  std::vector<std::uint8_t> v(cx + 2, 255);
  for (int zs = 0; zs < c.z; ++zs) {
    const int z = up_z ? c.z - 1 - zs : zs, zn = up_z ? z + 1 : z - 1;
    for (int ys = 0; ys < c.y; ++ys) {
      const int y = up_y ? c.y - 1 - ys : ys, yn = up_y ? y + 1 : y - 1;
      auto row_at = [&](int zz, int yy) { return out.data() + (std::size_t(zz) * std::size_t(c.y) + std::size_t(yy)) * cx; };
      std::uint8_t* row = row_at(z, y);
      const std::uint8_t* ahead[3];
      int na = 0;
      const bool has_y = yn >= 0 && yn < c.y, has_z = zn >= 0 && zn < c.z;
      if (has_y) ahead[na++] = row_at(z, yn);
      if (has_z) ahead[na++] = row_at(zn, y);
      if (has_y && has_z) ahead[na++] = row_at(zn, yn);
      if (na > 0) {
        std::uint8_t* vm = v.data() + 1;
        min_of_rows(ahead, na, cx, vm);
        // The neighbour ahead in x: vm[x + 1] going up, vm[x - 1] going down (v's 255 at the ends).
        const std::uint8_t* side = up_x ? v.data() + 2 : v.data();
        std::size_t x = 0;
#if defined(__SSE2__)
        const __m128i one = _mm_set1_epi8(1);
        for (; x + 16 <= cx; x += 16) {
          const __m128i h = _mm_min_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(vm + x)),
                                         _mm_loadu_si128(reinterpret_cast<const __m128i*>(side + x)));
          __m128i* o = reinterpret_cast<__m128i*>(row + x);
          _mm_storeu_si128(o, _mm_min_epu8(_mm_loadu_si128(o), _mm_adds_epu8(h, one)));
        }
#endif
        for (; x < cx; ++x) {
          const int h = std::min(vm[x], side[x]);
          row[x] = std::uint8_t(std::min(int(row[x]), std::min(h + 1, 255)));
        }
      }
      // The neighbour ahead in the row itself: a scan from the row's far end.
      if (up_x) scan_backward(row, cx);
      else scan_forward(row, cx);
    }
  }
}

}  // namespace

std::vector<std::uint8_t> octant_distances(const EmptySpaceMap& m, int octant) {
  std::vector<std::uint8_t> out(m.distance.size());
  for (std::size_t b = 0; b < out.size(); ++b) out[b] = m.distance[b] == 0 ? 0 : 255;
  if (m.empty_bricks < out.size()) octant_pass(out, m.count, octant);  // else nothing occupied: all saturate
  return out;
}

namespace {

#if defined(__SSE2__)
// Which of four bricks ClassificationLut::transparent calls not transparent, as the low 4 bits
// (bit i: brick i), from the same float operations in the same order, lane by lane: std::max(a,
// 0) and std::min(a, last) keep a NaN as they do (a < 0 ? 0 : a; last < a ? last : a), and a
// NaN range counts as visible.
[[gnu::always_inline]] inline int visible4(const ClassificationLut& lut, __m128 vlo, __m128 vhi) {
  const __m128 sign = _mm_set1_ps(-0.f), k = _mm_set1_ps(4e-6f), tiny = _mm_set1_ps(1e-30f);
  const __m128 lo = _mm_set1_ps(lut.lo), scale = _mm_set1_ps(lut.scale), last = _mm_set1_ps(lut.last_index);
  const __m128 zero = _mm_setzero_ps();
  auto continuous = [&](__m128 v) {
    const __m128 a = _mm_mul_ps(_mm_sub_ps(v, lo), scale);
    const __m128 b = _mm_andnot_ps(_mm_cmplt_ps(a, zero), a);
    const __m128 over = _mm_cmplt_ps(last, b);
    return _mm_or_ps(_mm_and_ps(over, last), _mm_andnot_ps(over, b));
  };
  const __m128 slack_lo = _mm_add_ps(_mm_mul_ps(k, _mm_andnot_ps(sign, vlo)), tiny);
  const __m128 slack_hi = _mm_add_ps(_mm_mul_ps(k, _mm_andnot_ps(sign, vhi)), tiny);
  const __m128 flo = continuous(_mm_sub_ps(vlo, slack_lo)), fhi = continuous(_mm_add_ps(vhi, slack_hi));
  const __m128 ordered = _mm_cmple_ps(flo, fhi);
  // Lanes that are not ordered hold NaN or garbage: index 0 there (their answer is "visible").
  const __m128i ia = _mm_and_si128(_mm_cvttps_epi32(flo), _mm_castps_si128(ordered));
  __m128i ib = _mm_and_si128(_mm_cvttps_epi32(fhi), _mm_castps_si128(ordered));
  ib = _mm_sub_epi32(ib, _mm_and_si128(_mm_castps_si128(_mm_cmplt_ps(_mm_cvtepi32_ps(ib), fhi)),
                                       _mm_castps_si128(ordered)));
  alignas(16) std::uint32_t a[4], b[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(a), ia);
  _mm_store_si128(reinterpret_cast<__m128i*>(b), ib);
  const int unordered = ~_mm_movemask_ps(ordered) & 0xf;
  const std::uint32_t* before = lut.opaque_before.data();
  int visible = unordered;
  for (int i = 0; i < 4; ++i) visible |= int(before[b[i] + 1] != before[a[i]]) << i;
  return visible;
}
#endif

#if defined(__SSE2__)
// Four brick bounds as floats (exact: float(v) of each).
__m128 four_floats(const float* p) { return _mm_loadu_ps(p); }
__m128 four_floats(const std::int16_t* p) {
  const __m128i v = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p));
  return _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(v, v), 16));
}
__m128 four_floats(const std::uint16_t* p) {
  const __m128i v = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(p));
  return _mm_cvtepi32_ps(_mm_unpacklo_epi16(v, _mm_setzero_si128()));
}
__m128 four_floats(const std::uint8_t* p) {
  std::int32_t bytes;
  std::memcpy(&bytes, p, 4);
  const __m128i v = _mm_unpacklo_epi8(_mm_cvtsi32_si128(bytes), _mm_setzero_si128());
  return _mm_cvtepi32_ps(_mm_unpacklo_epi16(v, _mm_setzero_si128()));
}
#endif

// Occupancy bits from a per-brick visibility rule (`row_bits(first brick, bricks, words)`
// ORs the visible bricks of one row into its words), in parallel over rows; then the distances
// the ray jumps use.
// The map from the occupancy bits (row r of bricks at words [r * words, (r + 1) * words)).
// With the octant distances of `octants` (bit o: EmptySpaceMap::octant[o]) too: each octant's
// pass and the cube distances' two passes start from the same occupancy and are independent, so
// they run side by side (a first frame otherwise waits for them one after another; each pass is
// serial along its rows).
EmptySpaceMap map_from_bits(const glm::ivec3& count, const std::vector<std::uint64_t>& covered, std::size_t occupied,
                            unsigned octants) {
  EmptySpaceMap m;
  m.count = count;
  const std::size_t cx = std::size_t(count.x), rows = std::size_t(count.y) * std::size_t(count.z);
  m.empty_bricks = cx * rows - occupied;
  const std::vector<std::uint8_t> occ = occupancy_bytes(count, covered, (cx + 63) / 64);
  int todo[8], n = 0;
  for (int o = 0; o < 8; ++o)
    if (octants >> o & 1u) todo[n++] = o;
  tbb::parallel_for(tbb::blocked_range<int>(0, n + 1, 1), [&](const tbb::blocked_range<int>& r) {
    for (int i = r.begin(); i != r.end(); ++i) {
      std::vector<std::uint8_t>& d = i == 0 ? m.distance : m.octant[todo[i - 1]];
      d = occ;
      if (occupied == 0) continue;  // nothing occupied: every distance saturates
      if (i == 0) chamfer_distance(m);
      else octant_pass(d, count, todo[i - 1]);
    }
  });
  return m;
}

std::size_t popcount(const std::uint64_t* w, std::size_t words) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < words; ++i) n += std::size_t(__builtin_popcountll(w[i]));
  return n;
}

// Occupancy bits from a per-brick visibility rule (`row_bits(first brick, bricks, words)`
// ORs the visible bricks of one row into its words), in parallel over rows; then the distances
// the ray jumps use.
template <class RowBits>
EmptySpaceMap classify_bricks_by(const glm::ivec3& count, unsigned octants, RowBits row_bits) {
  const std::size_t cx = std::size_t(count.x);
  const std::size_t words = (cx + 63) / 64, rows = std::size_t(count.y) * std::size_t(count.z);
  std::vector<std::uint64_t> covered(words * rows, 0);
  std::atomic<std::size_t> occupied{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 64), [&](const tbb::blocked_range<std::size_t>& r) {
    std::size_t n = 0;
    for (std::size_t row = r.begin(); row != r.end(); ++row) {
      std::uint64_t* w = covered.data() + row * words;
      row_bits(row * cx, cx, w);
      n += popcount(w, words);
    }
    occupied += n;
  });
  return map_from_bits(count, covered, occupied, octants);
}

// The visible bricks among lo[0, n), hi[0, n) by the table, ORed into the words w.
template <class T>
void lut_row_bits(const ClassificationLut& lut, const T* lo, const T* hi, std::size_t n, std::uint64_t* w) {
  std::size_t x = 0;
#if defined(__SSE2__)
  // Groups of 4 never straddle a word (64 is a multiple of 4).
  for (; x + 4 <= n; x += 4) w[x / 64] |= std::uint64_t(visible4(lut, four_floats(lo + x), four_floats(hi + x))) << (x % 64);
#endif
  for (; x < n; ++x) w[x / 64] |= std::uint64_t(!lut.transparent(float(lo[x]), float(hi[x]))) << (x % 64);
}

}  // namespace

MinMaxBricks build_minmax_bricks(const Volume& volume, const LabelVolume* labels) {
  MinMaxBricks out;
  const glm::ivec3 n = volume.geometry.dims;
  out.dims = n;
  out.count = brick_count(n);
  const std::size_t bricks = std::size_t(out.count.x) * out.count.y * out.count.z;
  out.voxels = std::visit([](const auto& v) -> const void* { return v.data(); }, volume.voxels);
  out.labels = labels ? labels->labels.data() : nullptr;
  std::visit(
      [&](const auto& voxels) {
        using T = typename std::decay_t<decltype(voxels)>::value_type;
        std::vector<T> lo(bricks), hi(bricks);
        brick_ranges(voxels, n, out.count, lo, hi, [](std::size_t, std::size_t) {});
        out.lo = std::move(lo);
        out.hi = std::move(hi);
      },
      volume.voxels);
  if (labels) brick_labels(*labels, n, out.count, out);
  return out;
}

namespace {

EmptySpaceMap classify_ranges(const glm::ivec3& count, const VoxelStorage& lo_storage, const VoxelStorage& hi_storage,
                              const ClassificationLut& lut, unsigned octants) {
  return std::visit(
      [&](const auto& lo) {
        using T = typename std::decay_t<decltype(lo)>::value_type;
        const auto& hi = std::get<std::vector<T>>(hi_storage);
        return classify_bricks_by(count, octants, [&](std::size_t first, std::size_t n, std::uint64_t* w) {
          lut_row_bits(lut, lo.data() + first, hi.data() + first, n, w);
        });
      },
      lo_storage);
}

}  // namespace

EmptySpaceMap classify_bricks(const MinMaxBricks& bricks, const ClassificationLut& lut, unsigned octants) {
  return classify_ranges(bricks.count, bricks.lo, bricks.hi, lut, octants);
}

EmptySpaceMap classify_bricks(const VolumeBricks& bricks, const ClassificationLut& lut, unsigned octants) {
  return classify_ranges(bricks.count, bricks.lo, bricks.hi, lut, octants);
}

namespace {

// The bricks of a volume without labels, and the table's occupancy bits of each row of bricks
// computed as soon as the row's ranges are done.
struct BricksAndBits {
  MinMaxBricks bricks;
  std::vector<std::uint64_t> covered;
  std::size_t occupied = 0;
};

BricksAndBits bricks_and_bits(const Volume& volume, const ClassificationLut& lut) {
  BricksAndBits r;
  MinMaxBricks& out = r.bricks;
  const glm::ivec3 n = volume.geometry.dims;
  out.dims = n;
  out.count = brick_count(n);
  const std::size_t cx = std::size_t(out.count.x), words = (cx + 63) / 64;
  const std::size_t bricks = cx * std::size_t(out.count.y) * std::size_t(out.count.z);
  out.voxels = std::visit([](const auto& v) -> const void* { return v.data(); }, volume.voxels);
  r.covered.assign(words * std::size_t(out.count.y) * std::size_t(out.count.z), 0);
  std::atomic<std::size_t> occupied{0};
  std::visit(
      [&](const auto& voxels) {
        using T = typename std::decay_t<decltype(voxels)>::value_type;
        std::vector<T> lo(bricks), hi(bricks);
        brick_ranges(voxels, n, out.count, lo, hi, [&](std::size_t row, std::size_t first) {
          std::uint64_t* w = r.covered.data() + row * words;
          lut_row_bits(lut, lo.data() + first, hi.data() + first, cx, w);
          occupied.fetch_add(popcount(w, words), std::memory_order_relaxed);
        });
        out.lo = std::move(lo);
        out.hi = std::move(hi);
      },
      volume.voxels);
  r.occupied = occupied;
  return r;
}

}  // namespace

std::pair<MinMaxBricks, EmptySpaceMap> build_bricks_and_classify(const Volume& volume, const ClassificationLut& lut) {
  BricksAndBits r = bricks_and_bits(volume, lut);
  EmptySpaceMap map = map_from_bits(r.bricks.count, r.covered, r.occupied, 0);
  return {std::move(r.bricks), std::move(map)};
}

EmptySpaceMap classify_bricks(const MinMaxBricks& bricks, const LabelClassification& labels, unsigned octants) {
  return classify_bricks_by(bricks.count, octants, [&](std::size_t first, std::size_t n, std::uint64_t* w) {
    for (std::size_t x = 0; x < n; ++x) {
      const std::size_t b = first + x;
      bool visible = false;
      for (std::uint32_t i = bricks.label_begin[b]; i < bricks.label_begin[b + 1] && !visible; ++i)
        visible = !labels.transparent(bricks.label_values[i], bricks.lo_at(b), bricks.hi_at(b));
      w[x / 64] |= std::uint64_t(visible) << (x % 64);
    }
  });
}

std::uint64_t volume_fingerprint(const Volume& volume, const LabelVolume* labels) {
  std::uint64_t h = voxel_fingerprint(volume.voxels);
  if (!labels) return h;
  auto mix = [&](std::uint64_t x) { h = (h ^ x) * 1099511628211ull; };
  const std::size_t n = labels->labels.size();
  mix(n);
  const std::size_t count = std::min<std::size_t>(n, 4096);
  for (std::size_t i = 0; i < count; ++i) mix(std::uint64_t(labels->labels[i * n / count]));
  return h;
}

const EmptySpaceMap& EmptySpaceCache::get(const Volume& volume, const LabelVolume* labels,
                                          const ClassificationLut& lut,
                                          const LabelClassification* label_classes, unsigned octants) {
  const void* voxels = std::visit([](const auto& v) -> const void* { return v.data(); }, volume.voxels);
  const void* label_data = labels ? labels->labels.data() : nullptr;
  const std::uint64_t fingerprint = volume_fingerprint(volume, labels);
  last_bricks_ms = last_map_ms = 0.0;
  const std::uint64_t key = label_classes ? label_classes->transparency_key() ^ 0x9e3779b97f4a7c15ull
                                          : lut.transparency_key();
  if (!labels && !label_classes && volume.bricks && volume.bricks->describe(volume, fingerprint)) {
    // The reader built the ranges while it read the voxels (in load_ms): only the table's
    // occupancy and the distances are left, the same map as from bricks built here.
    if (volume_bricks_ != volume.bricks || !have_map_ || key != key_) {
      const auto start = Clock::now();
      map_ = classify_bricks(*volume.bricks, lut, octants);
      last_map_ms = ms_since(start);
      octant_builds += std::popcount(octants & 0xffu);
      volume_bricks_ = volume.bricks;
      bricks_ = {};
      key_ = key;
      have_map_ = true;
      ++map_builds;
    }
    return map_;
  }
  if (volume_bricks_) {  // the map was from another volume's own bricks
    volume_bricks_.reset();
    have_map_ = false;
  }
  if (bricks_.voxels != voxels || bricks_.labels != label_data || bricks_.dims != volume.geometry.dims ||
      bricks_.fingerprint != fingerprint || bricks_.brick_count() == 0) {
    const auto start = Clock::now();
    if (!labels && !label_classes) {
      // The table's occupancy in the same pass (build_bricks_and_classify): the distances are
      // what is left for the map.
      BricksAndBits r = bricks_and_bits(volume, lut);
      bricks_ = std::move(r.bricks);
      last_bricks_ms = ms_since(start);
      const auto map_start = Clock::now();
      map_ = map_from_bits(bricks_.count, r.covered, r.occupied, octants);
      last_map_ms = ms_since(map_start);
      octant_builds += std::popcount(octants & 0xffu);
      key_ = key;
      have_map_ = true;
      ++map_builds;
    } else {
      bricks_ = build_minmax_bricks(volume, labels);
      last_bricks_ms = ms_since(start);
      have_map_ = false;
    }
    bricks_.fingerprint = fingerprint;
    ++brick_builds;
  }
  if (!have_map_ || key != key_) {
    const auto start = Clock::now();
    map_ = label_classes ? classify_bricks(bricks_, *label_classes, octants) : classify_bricks(bricks_, lut, octants);
    last_map_ms = ms_since(start);
    octant_builds += std::popcount(octants & 0xffu);
    key_ = key;
    have_map_ = true;
    ++map_builds;
  }
  return map_;
}

std::vector<std::uint32_t> occupied_shell(const EmptySpaceMap& m) {
  const glm::ivec3 sc = super_count(m.count);
  const std::size_t n = std::size_t(sc.x) * std::size_t(sc.y) * std::size_t(sc.z);
  std::vector<std::uint8_t> occupied(n, 0);
  const std::size_t cx = std::size_t(m.count.x), cy = std::size_t(m.count.y);
  for (int z = 0; z < m.count.z; ++z)
    for (int y = 0; y < m.count.y; ++y) {
      const std::uint8_t* row = m.distance.data() + (std::size_t(z) * cy + std::size_t(y)) * cx;
      std::uint8_t* srow = occupied.data() + (std::size_t(z >> kSuperBrickShift) * std::size_t(sc.y) +
                                              std::size_t(y >> kSuperBrickShift)) * std::size_t(sc.x);
      for (int x = 0; x < m.count.x; ++x) srow[x >> kSuperBrickShift] |= row[x] == 0 ? 1 : 0;
    }
  std::vector<std::uint32_t> shell;
  auto at = [&](int x, int y, int z) {
    return (std::size_t(z) * std::size_t(sc.y) + std::size_t(y)) * std::size_t(sc.x) + std::size_t(x);
  };
  for (int z = 0; z < sc.z; ++z)
    for (int y = 0; y < sc.y; ++y)
      for (int x = 0; x < sc.x; ++x) {
        if (!occupied[at(x, y, z)]) continue;
        const bool inner = x > 0 && x + 1 < sc.x && y > 0 && y + 1 < sc.y && z > 0 && z + 1 < sc.z &&
                           occupied[at(x - 1, y, z)] && occupied[at(x + 1, y, z)] && occupied[at(x, y - 1, z)] &&
                           occupied[at(x, y + 1, z)] && occupied[at(x, y, z - 1)] && occupied[at(x, y, z + 1)];
        if (!inner) shell.push_back(std::uint32_t(at(x, y, z)));
      }
  return shell;
}

double EmptySpaceCache::prepare_shell() {
  if (!have_map_ || map_.has_shell) return 0.0;
  const auto start = Clock::now();
  map_.shell = occupied_shell(map_);
  map_.has_shell = true;
  return ms_since(start);
}

double EmptySpaceCache::prepare_octants(unsigned mask) {
  if (!have_map_) return 0.0;
  int todo[8], n = 0;
  for (int o = 0; o < 8; ++o)
    if ((mask >> o & 1u) && map_.octant[o].empty()) todo[n++] = o;
  if (n == 0) return 0.0;
  const auto start = Clock::now();
  tbb::parallel_for(0, n, [&](int i) { map_.octant[todo[i]] = octant_distances(map_, todo[i]); });
  octant_builds += n;
  return ms_since(start);
}

}  // namespace rvx
