#pragma once
// Trilinear sampling of the voxels in index space: plain data read by the per-sample loop.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <type_traits>
#if defined(__SSE4_1__)
#include <smmintrin.h>  // mul_u32's _mm_mullo_epi32
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <glm/glm.hpp>

#include "scene/volume.h"

namespace rvx {

// The cell (8 voxels) a continuous index position falls in, and the position inside it.
// i, j, k: the cell's lowest voxel; base: its linear index. Positions outside [0, n-1] are
// clamped to the edge, so every position has a cell.
struct SampleCell {
  std::size_t base;
  int i, j, k;
  float fx, fy, fz;
};

// Cell geometry of a grid, shared by the intensity sampler, the label lookup and the bricks.
struct CellLocator {
  int nx = 0, ny = 0, nz = 0;
  std::size_t stride_y = 0, stride_z = 0;
  std::size_t di = 0, dj = 0, dk = 0;  // offsets to the other corners (0 along a 1-voxel axis)
  // The clamp bounds, kept rather than derived per sample: locate() runs for every sample, and
  // deriving them would make conversions and selects a good part of its instructions.
  float x_max = 0.f, y_max = 0.f, z_max = 0.f;  // n - 1: the last voxel's index
  int i_max = 0, j_max = 0, k_max = 0;          // max(n - 2, 0): the last cell's lowest voxel
  // Every voxel index fits 32 bits (fewer than 2^32 voxels): the four-lane path computes cell
  // offsets in 32-bit lanes (locate4_at) and keeps to volumes where it may.
  bool offsets32 = false;
  // Fewer than 2^24 voxels: every cell offset k stride_z + j stride_y + i, and every partial sum
  // of it, is an integer below 2^24, exact in float, so the four-lane path computes the offsets
  // from the indices it already holds as floats (cells4_of; SSE2 has no 32-bit lane multiply).
  bool offsets_in_float = false;

  CellLocator() = default;
  explicit CellLocator(const glm::ivec3& dims)
      : nx(dims.x), ny(dims.y), nz(dims.z), stride_y(std::size_t(nx)),
        stride_z(std::size_t(nx) * std::size_t(ny)), di(nx > 1 ? 1 : 0),
        dj(ny > 1 ? stride_y : 0), dk(nz > 1 ? stride_z : 0), x_max(float(nx - 1)),
        y_max(float(ny - 1)), z_max(float(nz - 1)), i_max(std::max(nx - 2, 0)),
        j_max(std::max(ny - 2, 0)), k_max(std::max(nz - 2, 0)),
        offsets32(std::uint64_t(nx) * std::uint64_t(ny) * std::uint64_t(nz) <= std::uint64_t(UINT32_MAX)),
        offsets_in_float(std::uint64_t(nx) * std::uint64_t(ny) * std::uint64_t(nz) <= (std::uint64_t(1) << 24)) {}

  // min(max(.)) is std::clamp for every non-NaN value and compiles to two select instructions.
  [[gnu::always_inline]] SampleCell locate(const glm::vec3& p) const {
    const float x = std::min(std::max(p.x, 0.f), x_max);
    const float y = std::min(std::max(p.y, 0.f), y_max);
    const float z = std::min(std::max(p.z, 0.f), z_max);
    const int i = std::min(int(x), i_max);
    const int j = std::min(int(y), j_max);
    const int k = std::min(int(z), k_max);
    return {std::size_t(k) * stride_z + std::size_t(j) * stride_y + std::size_t(i), i, j, k,
            x - float(i), y - float(j), z - float(k)};
  }
};

#if defined(__SSE2__)
// Four samples located at once, one per lane: the positions o + mid_l d with
// mid_l = t0 + float(k + l) s + 0.5 s. Each lane does exactly the arithmetic of the scalar
// sample position and CellLocator::locate (same bits); the scalar loop spent a third of its
// instructions there.
struct Cells4 {
  std::uint32_t base[4];  // CellLocator::offsets32: every voxel index fits
  __m128 fx, fy, fz;
};

// a * b in 32-bit lanes (the low 32 bits; b the same in every lane). SSE2 has no 32-bit lane
// multiply (pmulld is SSE4.1): two 32x32 -> 64-bit multiplies of the even and the odd lanes.
[[gnu::always_inline]] inline __m128i mul_u32(__m128i a, __m128i b) {
#if defined(__SSE4_1__)
  return _mm_mullo_epi32(a, b);
#else
  const __m128i even = _mm_mul_epu32(a, b);
  const __m128i odd = _mm_mul_epu32(_mm_srli_epi64(a, 32), b);
  return _mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                            _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0)));
#endif
}

// A CellLocator's clamp bounds and strides broadcast to four lanes, once per frame: the
// broadcasts, repeated for every four-sample group of a ray (the compiler cannot keep them in
// registers across the interleaved rays' steps), were the hit-free march's most costly line.
struct CellLanes {
  __m128 max_index[3];  // x_max, y_max, z_max
  __m128 max_cell[3];   // float(i_max), float(j_max), float(k_max)
  __m128i stride_y, stride_z;
  __m128 stride_y_f, stride_z_f;  // the same as floats (exact where offsets_in_float)
  // CellLocator::offsets_in_float; a test may clear it to take the integer offsets (the same
  // values) on a small volume.
  bool offsets_in_float;
  explicit CellLanes(const CellLocator& c)
      : max_index{_mm_set1_ps(c.x_max), _mm_set1_ps(c.y_max), _mm_set1_ps(c.z_max)},
        max_cell{_mm_set1_ps(float(c.i_max)), _mm_set1_ps(float(c.j_max)), _mm_set1_ps(float(c.k_max))},
        stride_y(_mm_set1_epi32(int(std::uint32_t(c.stride_y)))),
        stride_z(_mm_set1_epi32(int(std::uint32_t(c.stride_z)))), stride_y_f(_mm_set1_ps(float(c.stride_y))),
        stride_z_f(_mm_set1_ps(float(c.stride_z))), offsets_in_float(c.offsets_in_float) {}
};

// Four positions, one per lane, located each exactly as CellLocator::locate does (same bits;
// the cells' offsets as 32-bit integers, needs CellLocator::offsets32). The offsets stay in
// 32-bit lanes: as 64-bit products, vectorised, they took about a fifth of a gradient's
// instructions (docs/measurements.md).
// locate4_at in two halves: the cells' indices and fractions per axis, then their offsets. The
// compositor tests lane 0's brick between the two (an empty brick needs no offsets).
struct Axes4 {
  __m128i i, j, k;
  __m128 fi, fj, fk;  // i, j, k as floats (for the fractions, and the offsets in float)
  __m128 fx, fy, fz;
  // Lane 0's cell indices (what CellLocator::locate gives for lane 0's position).
  int i0() const { return _mm_cvtsi128_si32(i); }
  int j0() const { return _mm_cvtsi128_si32(j); }
  int k0() const { return _mm_cvtsi128_si32(k); }
};
[[gnu::always_inline]] inline Axes4 axes4_at(const CellLanes& c, __m128 px, __m128 py, __m128 pz) {
  const __m128 zero = _mm_setzero_ps();
  auto axis = [&](__m128 p, int a, __m128& index, __m128& frac) __attribute__((always_inline)) {
    const __m128 x = _mm_min_ps(_mm_max_ps(p, zero), c.max_index[a]);
    // min(int(x), max_cell) = int(min(x, max_cell)) for x >= 0: one conversion, no integer min
    // (SSE2 has none for 32-bit lanes).
    const __m128i i = _mm_cvttps_epi32(_mm_min_ps(x, c.max_cell[a]));
    index = _mm_cvtepi32_ps(i);
    frac = _mm_sub_ps(x, index);
    return i;
  };
  Axes4 r;
  r.i = axis(px, 0, r.fi, r.fx);
  r.j = axis(py, 1, r.fj, r.fy);
  r.k = axis(pz, 2, r.fk, r.fz);
  return r;
}
[[gnu::always_inline]] inline Cells4 cells4_of(const CellLanes& c, const Axes4& a) {
  Cells4 r;
  r.fx = a.fx, r.fy = a.fy, r.fz = a.fz;
  // k stride_z + j stride_y + i < 2^32 (offsets32), so the 32-bit lanes hold it whole; below
  // 2^24 (offsets_in_float) every product and sum of it is exact in float: 5 instructions
  // instead of the 14 of two emulated 32-bit multiplies (ch2bet's 7.1M voxels take it).
  const __m128i base =
      c.offsets_in_float
          ? _mm_cvttps_epi32(_mm_add_ps(_mm_add_ps(_mm_mul_ps(a.fk, c.stride_z_f), _mm_mul_ps(a.fj, c.stride_y_f)), a.fi))
          : _mm_add_epi32(_mm_add_epi32(mul_u32(a.k, c.stride_z), mul_u32(a.j, c.stride_y)), a.i);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(r.base), base);
  return r;
}
[[gnu::always_inline]] inline Cells4 locate4_at(const CellLanes& c, __m128 px, __m128 py, __m128 pz) {
  return cells4_of(c, axes4_at(c, px, py, pz));
}
[[gnu::always_inline]] inline Cells4 locate4_at(const CellLocator& c, __m128 px, __m128 py, __m128 pz) {
  return locate4_at(CellLanes(c), px, py, pz);
}

// A ray's constants broadcast to four lanes, once per ray: its origin, direction, the segment
// grid's origin t0, the step s and s / 2.
struct RayLanes {
  __m128 o[3], d[3];
  __m128 t0, s, half_s;
  RayLanes() = default;
  RayLanes(const glm::vec3& o_, const glm::vec3& d_, float t0_, float s_)
      : o{_mm_set1_ps(o_.x), _mm_set1_ps(o_.y), _mm_set1_ps(o_.z)},
        d{_mm_set1_ps(d_.x), _mm_set1_ps(d_.y), _mm_set1_ps(d_.z)}, t0(_mm_set1_ps(t0_)), s(_mm_set1_ps(s_)),
        half_s(_mm_set1_ps(0.5f * s_)) {}
};

// The positions o + mid_l d, mid_l = t0 + float(k + l) s + 0.5 s, of four consecutive samples.
[[gnu::always_inline]] inline void positions4(const RayLanes& r, int k, __m128& px, __m128& py, __m128& pz) {
  const __m128 kf = _mm_cvtepi32_ps(_mm_add_epi32(_mm_set1_epi32(k), _mm_setr_epi32(0, 1, 2, 3)));
  const __m128 mid = _mm_add_ps(_mm_add_ps(r.t0, _mm_mul_ps(kf, r.s)), r.half_s);
  px = _mm_add_ps(r.o[0], _mm_mul_ps(mid, r.d[0]));
  py = _mm_add_ps(r.o[1], _mm_mul_ps(mid, r.d[1]));
  pz = _mm_add_ps(r.o[2], _mm_mul_ps(mid, r.d[2]));
}
[[gnu::always_inline]] inline void positions4(const glm::vec3& o, const glm::vec3& d, float t0, float s, int k,
                                              __m128& px, __m128& py, __m128& pz) {
  positions4(RayLanes(o, d, t0, s), k, px, py, pz);
}

[[gnu::always_inline]] inline Cells4 locate4(const CellLanes& c, const RayLanes& r, int k) {
  __m128 px, py, pz;
  positions4(r, k, px, py, pz);
  return locate4_at(c, px, py, pz);
}
[[gnu::always_inline]] inline Cells4 locate4(const CellLocator& c, const glm::vec3& o, const glm::vec3& d,
                                             float t0, float s, int k) {
  return locate4(CellLanes(c), RayLanes(o, d, t0, s), k);
}
#else
// Without SSE2 the compositor keeps to one sample at a time; these stand in for the lanes.
struct CellLanes {
  explicit CellLanes(const CellLocator&) {}
};
struct RayLanes {
  RayLanes() = default;
  RayLanes(const glm::vec3&, const glm::vec3&, float, float) {}
};
#endif

// Voxel types with the four-lane sampling path. Float volumes keep the scalar one, which is
// also the reference the four-lane path is tested against (bit for bit, same voxel values).
template <class Voxel>
inline constexpr bool kFourLaneVoxel = std::is_same_v<Voxel, std::uint8_t> || std::is_same_v<Voxel, std::int16_t> ||
                                       std::is_same_v<Voxel, std::uint16_t>;

template <class Voxel>
struct VolumeSampler {
  const Voxel* data = nullptr;
  CellLocator cells;

  explicit VolumeSampler(const Volume& v)
      : data(std::get<std::vector<Voxel>>(v.voxels).data()), cells(v.geometry.dims) {}

  [[gnu::always_inline]] float interpolate(const SampleCell& c) const {
    const std::size_t di = cells.di, dj = cells.dj, dk = cells.dk;
    const Voxel* b = data + c.base;
#if defined(__SSE2__)
    if constexpr (std::is_same_v<Voxel, std::uint8_t>)
      if (di == 1) return interpolate_u8_sse2(b, c, dj, dk);
#endif
    const float c00 = float(b[0]) + (float(b[di]) - float(b[0])) * c.fx;
    const float c10 = float(b[dj]) + (float(b[dj + di]) - float(b[dj])) * c.fx;
    const float c01 = float(b[dk]) + (float(b[dk + di]) - float(b[dk])) * c.fx;
    const float c11 = float(b[dk + dj]) + (float(b[dk + dj + di]) - float(b[dk + dj])) * c.fx;
    const float c0 = c00 + (c10 - c00) * c.fy;
    const float c1 = c01 + (c11 - c01) * c.fy;
    return c0 + (c1 - c0) * c.fz;
  }

#if defined(__SSE2__)
  // The same arithmetic as the scalar code (each lerp a - b, * f, + b, in the same order, so the
  // same bits), four x-lerps at once. 8-bit voxels are the common MRI case; the scalar code
  // spends 16 instructions converting the corners one by one. With di == 1 the x-neighbours are
  // adjacent: four 16-bit loads fetch all 8 corners, widened and converted in one vector.
  [[gnu::always_inline]] static float interpolate_u8_sse2(const std::uint8_t* b, const SampleCell& c,
                                                          std::size_t dj, std::size_t dk) {
    auto pair = [](const std::uint8_t* q) {
      std::uint16_t v;
      std::memcpy(&v, q, 2);
      return int(v);
    };
    __m128i v = _mm_cvtsi32_si128(pair(b) | (pair(b + dj) << 16));
    v = _mm_insert_epi16(v, pair(b + dk), 2);
    v = _mm_insert_epi16(v, pair(b + dk + dj), 3);
    const __m128i zero = _mm_setzero_si128();
    v = _mm_unpacklo_epi8(v, zero);  // b0 b1 | bj bj1 | bk bk1 | bkj bkj1, 16-bit
    const __m128 f0 = _mm_cvtepi32_ps(_mm_unpacklo_epi16(v, zero));  // b0 b1 bj bj1
    const __m128 f1 = _mm_cvtepi32_ps(_mm_unpackhi_epi16(v, zero));  // bk bk1 bkj bkj1
    const __m128 lo = _mm_shuffle_ps(f0, f1, _MM_SHUFFLE(2, 0, 2, 0));  // b0 bj bk bkj
    const __m128 hi = _mm_shuffle_ps(f0, f1, _MM_SHUFFLE(3, 1, 3, 1));  // their +x neighbours
    // c00 c10 c01 c11
    const __m128 x = _mm_add_ps(lo, _mm_mul_ps(_mm_sub_ps(hi, lo), _mm_set1_ps(c.fx)));
    const __m128 y0 = _mm_shuffle_ps(x, x, _MM_SHUFFLE(2, 0, 2, 0));  // c00 c01
    const __m128 y1 = _mm_shuffle_ps(x, x, _MM_SHUFFLE(3, 1, 3, 1));  // c10 c11
    const __m128 y = _mm_add_ps(y0, _mm_mul_ps(_mm_sub_ps(y1, y0), _mm_set1_ps(c.fy)));  // c0 c1
    const float c0 = _mm_cvtss_f32(y), c1 = _mm_cvtss_f32(_mm_shuffle_ps(y, y, _MM_SHUFFLE(1, 1, 1, 1)));
    return c0 + (c1 - c0) * c.fz;
  }
#endif

#if defined(__SSE2__)
  // interpolate() of four located samples, lane by lane with the same arithmetic (8- and 16-bit
  // voxels with di == 1): per corner pair (a voxel and its +x neighbour, adjacent in memory),
  // the four samples' pairs in one vector of 32-bit lanes, split into the two voxels.
  [[gnu::always_inline]] __m128 interpolate4(const Cells4& c) const
    requires kFourLaneVoxel<Voxel>
  {
    const std::size_t dj = cells.dj, dk = cells.dk;
    if constexpr (std::is_same_v<Voxel, std::uint8_t>) {
      // 8-bit: a row's four corner pairs in 16-bit lanes (one insert per pair, straight from
      // memory), widened: the same integers as the 32-bit lanes below, so the same floats and
      // bits, with a third fewer instructions (the 32-bit lanes took a load, a move and a share
      // of the shuffles a pair).
      const std::uint8_t* const q[4] = {data + c.base[0], data + c.base[1], data + c.base[2], data + c.base[3]};
      auto pair16 = [](const std::uint8_t* p) __attribute__((always_inline)) {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return int(v);
      };
      // One row's four pairs in 16-bit lanes 0-3 (two rows in two registers rather than one: two
      // chains of four inserts instead of one of eight, the same instructions).
      auto row = [&](std::size_t r) __attribute__((always_inline)) {
        __m128i v = _mm_cvtsi32_si128(pair16(q[0] + r));
        v = _mm_insert_epi16(v, pair16(q[1] + r), 1);
        v = _mm_insert_epi16(v, pair16(q[2] + r), 2);
        v = _mm_insert_epi16(v, pair16(q[3] + r), 3);
        return v;
      };
      const __m128i zero = _mm_setzero_si128(), low = _mm_set1_epi32(0xffff);
      const __m128i rise = _mm_set1_epi32(0x0001ffff);  // 16-bit lanes (-1, 1): hi - lo by pmaddwd
      // Rows r0 and r1 lerped along x. The bytes widened to 16 bits put each pair's two voxels in
      // one 32-bit lane; lo and hi - lo from it in one instruction each (float(hi - lo) is
      // float(hi) - float(lo) exactly: the same bits as converting both, two conversions fewer).
      auto lerp_rows = [&](std::size_t r0, std::size_t r1, __m128& a, __m128& b) __attribute__((always_inline)) {
        const __m128i w0 = _mm_unpacklo_epi8(row(r0), zero), w1 = _mm_unpacklo_epi8(row(r1), zero);
        const __m128 lo0 = _mm_cvtepi32_ps(_mm_and_si128(w0, low)), d0 = _mm_cvtepi32_ps(_mm_madd_epi16(w0, rise));
        const __m128 lo1 = _mm_cvtepi32_ps(_mm_and_si128(w1, low)), d1 = _mm_cvtepi32_ps(_mm_madd_epi16(w1, rise));
        a = _mm_add_ps(lo0, _mm_mul_ps(d0, c.fx));
        b = _mm_add_ps(lo1, _mm_mul_ps(d1, c.fx));
      };
      __m128 c00, c10, c01, c11;
      lerp_rows(0, dj, c00, c10);
      lerp_rows(dk, dk + dj, c01, c11);
      const __m128 c0 = _mm_add_ps(c00, _mm_mul_ps(_mm_sub_ps(c10, c00), c.fy));
      const __m128 c1 = _mm_add_ps(c01, _mm_mul_ps(_mm_sub_ps(c11, c01), c.fy));
      return _mm_add_ps(c0, _mm_mul_ps(_mm_sub_ps(c1, c0), c.fz));
    }
    using Pair = std::conditional_t<sizeof(Voxel) == 1, std::uint16_t, std::uint32_t>;
    auto pair = [&](int l, std::size_t offset) __attribute__((always_inline)) {
      Pair v;
      std::memcpy(&v, data + std::size_t(c.base[l]) + offset, sizeof(Pair));
      return int(v);
    };
    auto lerp_x = [&](std::size_t offset) __attribute__((always_inline)) {
      const __m128i v = _mm_setr_epi32(pair(0, offset), pair(1, offset), pair(2, offset), pair(3, offset));
      if constexpr (std::is_same_v<Voxel, std::int16_t>) {
        // The sign-extended low half, and hi - lo by pmaddwd (16-bit lanes -1, 1): float(hi - lo)
        // is float(hi) - float(lo) exactly, the same bits with one conversion fewer.
        const __m128 lo = _mm_cvtepi32_ps(_mm_srai_epi32(_mm_slli_epi32(v, 16), 16));
        return _mm_add_ps(lo, _mm_mul_ps(_mm_cvtepi32_ps(_mm_madd_epi16(v, _mm_set1_epi32(0x0001ffff))), c.fx));
      } else {
        __m128i lo_i, hi_i;
        if constexpr (std::is_same_v<Voxel, std::uint8_t>) {
          lo_i = _mm_and_si128(v, _mm_set1_epi32(0xff));
          hi_i = _mm_srli_epi32(v, 8);
        } else {  // uint16 (pmaddwd's lanes are signed)
          lo_i = _mm_and_si128(v, _mm_set1_epi32(0xffff));
          hi_i = _mm_srli_epi32(v, 16);
        }
        const __m128 lo = _mm_cvtepi32_ps(lo_i), hi = _mm_cvtepi32_ps(hi_i);
        return _mm_add_ps(lo, _mm_mul_ps(_mm_sub_ps(hi, lo), c.fx));
      }
    };
    const __m128 c00 = lerp_x(0), c10 = lerp_x(dj), c01 = lerp_x(dk), c11 = lerp_x(dk + dj);
    const __m128 c0 = _mm_add_ps(c00, _mm_mul_ps(_mm_sub_ps(c10, c00), c.fy));
    const __m128 c1 = _mm_add_ps(c01, _mm_mul_ps(_mm_sub_ps(c11, c01), c.fy));
    return _mm_add_ps(c0, _mm_mul_ps(_mm_sub_ps(c1, c0), c.fz));
  }
#endif

#if defined(__SSE2__)
  // gradient_sampled() with its six samples in two four-lane runs (8- and 16-bit voxels, di == 1): each
  // lane's position is the scalar one's (p + 1, p - 1, and p + 0, p - 0 on the other axes, which
  // adding +-0 reproduces bit for bit, signed zeros included), located and interpolated with the
  // same arithmetic, so the gradient has the same bits. Shading takes one per lit sample, and the
  // scalar samples were about a third of a shaded frame.
  [[gnu::always_inline]] glm::vec3 gradient4(const glm::vec3& p) const
    requires kFourLaneVoxel<Voxel>
  {
    const __m128 px = _mm_set1_ps(p.x), py = _mm_set1_ps(p.y), pz = _mm_set1_ps(p.z);
    const __m128 step = _mm_setr_ps(1.f, -1.f, 0.f, -0.f), none = _mm_setr_ps(0.f, -0.f, 0.f, -0.f);
    const __m128 cross = _mm_setr_ps(0.f, -0.f, 1.f, -1.f);
    // Lanes: p + x, p - x, p + y, p - y; then p + z, p - z (twice).
    const __m128 a = interpolate4(locate4_at(cells, _mm_add_ps(px, step), _mm_add_ps(py, cross), _mm_add_ps(pz, none)));
    const __m128 b = interpolate4(locate4_at(cells, _mm_add_ps(px, none), _mm_add_ps(py, none), _mm_add_ps(pz, step)));
    alignas(16) float va[4], vb[4];
    _mm_store_ps(va, a);
    _mm_store_ps(vb, b);
    return 0.5f * glm::vec3(va[0] - va[1], va[2] - va[3], vb[0] - vb[1]);
  }
#endif

#if defined(__SSE2__)
  // gradient_in_cell of four located samples, one per lane, all interior (the same bits as the
  // scalar one in each lane): the cell's four voxel rows are loaded four voxels wide (columns -1
  // .. 2, for the x differences) and the eight rows around them two wide, 12 loads a sample
  // instead of the 24 voxel pairs and six locates of sampling the six neighbours.
  [[gnu::always_inline]] void gradients4_in_cells(const Cells4& c, __m128& gx, __m128& gy, __m128& gz) const
    requires kFourLaneVoxel<Voxel>
  {
    const std::ptrdiff_t dj = std::ptrdiff_t(cells.stride_y), dk = std::ptrdiff_t(cells.stride_z);
    const Voxel* const q[4] = {data + c.base[0], data + c.base[1], data + c.base[2], data + c.base[3]};
    const __m128i zero = _mm_setzero_si128();
    auto widen_lo = [&](__m128i v) __attribute__((always_inline)) {  // 16-bit lanes 0-3 to floats
      if constexpr (std::is_same_v<Voxel, std::int16_t>) return _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpacklo_epi16(v, v), 16));
      else return _mm_cvtepi32_ps(_mm_unpacklo_epi16(v, zero));
    };
    auto widen_hi = [&](__m128i v) __attribute__((always_inline)) {  // 16-bit lanes 4-7
      if constexpr (std::is_same_v<Voxel, std::int16_t>) return _mm_cvtepi32_ps(_mm_srai_epi32(_mm_unpackhi_epi16(v, v), 16));
      else return _mm_cvtepi32_ps(_mm_unpackhi_epi16(v, zero));
    };
    // Columns -1, 0, 1, 2 of `row` (an offset from the cell's voxel) in every lane.
    auto wide = [&](std::ptrdiff_t row, __m128 v[4]) __attribute__((always_inline)) {
      if constexpr (sizeof(Voxel) == 2) {
        auto load = [&](int l) __attribute__((always_inline)) {
          return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q[l] + row - 1));
        };
        const __m128i a = _mm_unpacklo_epi16(load(0), load(1)), b = _mm_unpacklo_epi16(load(2), load(3));
        const __m128i c01 = _mm_unpacklo_epi32(a, b), c23 = _mm_unpackhi_epi32(a, b);  // column-major, 4 lanes each
        v[0] = widen_lo(c01), v[1] = widen_hi(c01), v[2] = widen_lo(c23), v[3] = widen_hi(c23);
      } else {
        auto load = [&](int l) __attribute__((always_inline)) {
          std::int32_t x;
          std::memcpy(&x, q[l] + row - 1, 4);
          return _mm_cvtsi32_si128(x);
        };
        const __m128i a = _mm_unpacklo_epi8(load(0), load(1)), b = _mm_unpacklo_epi8(load(2), load(3));
        const __m128i t = _mm_unpacklo_epi16(a, b);  // column-major bytes
        const __m128i lo = _mm_unpacklo_epi8(t, zero), hi = _mm_unpackhi_epi8(t, zero);
        v[0] = widen_lo(lo), v[1] = widen_hi(lo), v[2] = widen_lo(hi), v[3] = widen_hi(hi);
      }
    };
    // Columns 0, 1 of `row` (as interpolate4 loads a corner pair).
    auto pair = [&](std::ptrdiff_t row, __m128& v0, __m128& v1) __attribute__((always_inline)) {
      using Pair = std::conditional_t<sizeof(Voxel) == 1, std::uint16_t, std::uint32_t>;
      auto load = [&](int l) __attribute__((always_inline)) {
        Pair x;
        std::memcpy(&x, q[l] + row, sizeof(Pair));
        return int(x);
      };
      const __m128i v = _mm_setr_epi32(load(0), load(1), load(2), load(3));
      __m128i lo, hi;
      if constexpr (std::is_same_v<Voxel, std::uint8_t>) {
        lo = _mm_and_si128(v, _mm_set1_epi32(0xff));
        hi = _mm_srli_epi32(v, 8);
      } else if constexpr (std::is_same_v<Voxel, std::uint16_t>) {
        lo = _mm_and_si128(v, _mm_set1_epi32(0xffff));
        hi = _mm_srli_epi32(v, 16);
      } else {
        lo = _mm_srai_epi32(_mm_slli_epi32(v, 16), 16);
        hi = _mm_srai_epi32(v, 16);
      }
      v0 = _mm_cvtepi32_ps(lo), v1 = _mm_cvtepi32_ps(hi);
    };
    auto lerp = [](__m128 a, __m128 b, __m128 f) __attribute__((always_inline)) {
      return _mm_add_ps(a, _mm_mul_ps(_mm_sub_ps(b, a), f));
    };
    __m128 w[4];
    __m128 m00, c00, p00, m10, c10, p10, m01, c01, p01, m11, c11, p11;
    wide(0, w), m00 = lerp(w[0], w[1], c.fx), c00 = lerp(w[1], w[2], c.fx), p00 = lerp(w[2], w[3], c.fx);
    wide(dj, w), m10 = lerp(w[0], w[1], c.fx), c10 = lerp(w[1], w[2], c.fx), p10 = lerp(w[2], w[3], c.fx);
    wide(dk, w), m01 = lerp(w[0], w[1], c.fx), c01 = lerp(w[1], w[2], c.fx), p01 = lerp(w[2], w[3], c.fx);
    wide(dj + dk, w), m11 = lerp(w[0], w[1], c.fx), c11 = lerp(w[1], w[2], c.fx), p11 = lerp(w[2], w[3], c.fx);
    auto row = [&](std::ptrdiff_t r) __attribute__((always_inline)) {
      __m128 v0, v1;
      pair(r, v0, v1);
      return lerp(v0, v1, c.fx);
    };
    const __m128 ym0 = row(-dj), yp0 = row(2 * dj), ym1 = row(dk - dj), yp1 = row(2 * dj + dk);
    const __m128 zm0 = row(-dk), zm1 = row(dj - dk), zp0 = row(2 * dk), zp1 = row(dj + 2 * dk);
    auto cell = [&](__m128 a00, __m128 a10, __m128 a01, __m128 a11) __attribute__((always_inline)) {
      return lerp(lerp(a00, a10, c.fy), lerp(a01, a11, c.fy), c.fz);
    };
    const __m128 half = _mm_set1_ps(0.5f);
    gx = _mm_mul_ps(half, _mm_sub_ps(cell(p00, p10, p01, p11), cell(m00, m10, m01, m11)));
    gy = _mm_mul_ps(half, _mm_sub_ps(cell(c10, yp0, c11, yp1), cell(ym0, c00, ym1, c01)));
    gz = _mm_mul_ps(half, _mm_sub_ps(cell(c01, c11, zp0, zp1), cell(zm0, zm1, c00, c10)));
  }

  // gradient() of four samples at positions (px, py, pz) located as `c` (locate4_at of them),
  // their x, y and z components in lanes: gradients4_in_cells where all four are interior (nearly
  // always), else each lane by gradient().
  [[gnu::always_inline]] void gradients4(__m128 px, __m128 py, __m128 pz, const Cells4& c, __m128& gx, __m128& gy,
                                         __m128& gz) const
    requires kFourLaneVoxel<Voxel>
  {
    // Interior cells are those of positions in [1, n - 2) on every axis (no clamping there).
    auto inside = [](__m128 x, int n) __attribute__((always_inline)) {
      return _mm_and_ps(_mm_cmpge_ps(x, _mm_set1_ps(1.f)), _mm_cmplt_ps(x, _mm_set1_ps(float(n - 2))));
    };
    const __m128 all = _mm_and_ps(_mm_and_ps(inside(px, cells.nx), inside(py, cells.ny)), inside(pz, cells.nz));
    if (_mm_movemask_ps(all) == 0xf) [[likely]] {
      gradients4_in_cells(c, gx, gy, gz);
      return;
    }
    alignas(16) float x[4], y[4], z[4];
    _mm_store_ps(x, px);
    _mm_store_ps(y, py);
    _mm_store_ps(z, pz);
    alignas(16) float g[3][4];
    for (int l = 0; l < 4; ++l) {
      const glm::vec3 v = gradient(glm::vec3(x[l], y[l], z[l]));
      g[0][l] = v.x, g[1][l] = v.y, g[2][l] = v.z;
    }
    gx = _mm_load_ps(g[0]), gy = _mm_load_ps(g[1]), gz = _mm_load_ps(g[2]);
  }
  // The same, one gradient per sample (positions only).
  void gradients4(__m128 px, __m128 py, __m128 pz, glm::vec3 out[4]) const
    requires kFourLaneVoxel<Voxel>
  {
    __m128 x, y, z;
    gradients4(px, py, pz, locate4_at(cells, px, py, pz), x, y, z);
    alignas(16) float gx[4], gy[4], gz[4];
    _mm_store_ps(gx, x);
    _mm_store_ps(gy, y);
    _mm_store_ps(gz, z);
    for (int l = 0; l < 4; ++l) out[l] = glm::vec3(gx[l], gy[l], gz[l]);
  }
#endif

  // Value at continuous index p; clamped to the edge voxels outside [0, n-1].
  float sample(const glm::vec3& p) const { return interpolate(cells.locate(p)); }

  // Central differences of the interpolated field, one voxel either side, per index unit. In an
  // interior cell (one voxel inside every face) each neighbour's value is the trilinear value of
  // the neighbouring cell with the sample's own fractions (gradient_in_cell: the same field
  // values, with the neighbours' rows shared); elsewhere the six neighbours are sampled, clamped.
  glm::vec3 gradient(const glm::vec3& p) const {
    const SampleCell c = cells.locate(p);
    if (interior(c)) [[likely]]
      return gradient_in_cell(c);
#if defined(__SSE2__)
    if constexpr (kFourLaneVoxel<Voxel>)
      if (cells.di == 1 && cells.offsets32) return gradient4(p);
#endif
    return gradient_sampled(p);
  }
  // The reference gradient() is tested against: the interior formula, or the six samples one at
  // a time.
  glm::vec3 gradient_scalar(const glm::vec3& p) const {
    const SampleCell c = cells.locate(p);
    return interior(c) ? gradient_in_cell(c) : gradient_sampled(p);
  }

  // 1 <= i <= nx - 3 and so on: every voxel gradient_in_cell reads exists, none clamped (and
  // then the six sampled neighbours' cells are this one's shifted by one, with the same
  // fractions up to the rounding of p +- 1).
  bool interior(const SampleCell& c) const {
    return c.i >= 1 && c.i <= cells.nx - 3 && c.j >= 1 && c.j <= cells.ny - 3 && c.k >= 1 && c.k <= cells.nz - 3;
  }
  // The gradient in an interior cell: f(cell shifted by one along an axis) with the cell's
  // fractions (interpolate()'s arithmetic, in its order), differenced. The x-lerps of the cell's
  // own four rows serve the y and z neighbours too.
  glm::vec3 gradient_in_cell(const SampleCell& c) const {
    const std::ptrdiff_t dj = std::ptrdiff_t(cells.stride_y), dk = std::ptrdiff_t(cells.stride_z);
    const std::ptrdiff_t di = std::ptrdiff_t(cells.di);
    const Voxel* b = data + c.base;
    auto lerp = [](float a, float v, float f) { return a + (v - a) * f; };
    // Row r (an offset from the cell's voxel) lerped in x from column `col`.
    auto lx = [&](std::ptrdiff_t r, std::ptrdiff_t col) {
      return lerp(float(b[r + col * di]), float(b[r + (col + 1) * di]), c.fx);
    };
    const float m00 = lx(0, -1), c00 = lx(0, 0), p00 = lx(0, 1);
    const float m10 = lx(dj, -1), c10 = lx(dj, 0), p10 = lx(dj, 1);
    const float m01 = lx(dk, -1), c01 = lx(dk, 0), p01 = lx(dk, 1);
    const float m11 = lx(dj + dk, -1), c11 = lx(dj + dk, 0), p11 = lx(dj + dk, 1);
    const float ym0 = lx(-dj, 0), yp0 = lx(2 * dj, 0), ym1 = lx(dk - dj, 0), yp1 = lx(2 * dj + dk, 0);
    const float zm0 = lx(-dk, 0), zm1 = lx(dj - dk, 0), zp0 = lx(2 * dk, 0), zp1 = lx(dj + 2 * dk, 0);
    auto cell = [&](float a00, float a10, float a01, float a11) {
      return lerp(lerp(a00, a10, c.fy), lerp(a01, a11, c.fy), c.fz);
    };
    return 0.5f * glm::vec3(cell(p00, p10, p01, p11) - cell(m00, m10, m01, m11),
                            cell(c10, yp0, c11, yp1) - cell(ym0, c00, ym1, c01),
                            cell(c01, c11, zp0, zp1) - cell(zm0, zm1, c00, c10));
  }
  // sample() at p + ((first + j + 1/2) l) d for j = 0..3 (the adaptive march's sub-samples),
  // located and interpolated in the lanes of locate4_at and interpolate4 where they apply (the
  // same bits), else one at a time.
  [[gnu::always_inline]] void sample4_along(const glm::vec3& p, const glm::vec3& d, int first, float l,
                                            float out[4]) const {
#if defined(__SSE2__)
    if constexpr (kFourLaneVoxel<Voxel>) {
      if (cells.di == 1 && cells.offsets32) {
        const __m128 t = _mm_setr_ps((float(first) + 0.5f) * l, (float(first + 1) + 0.5f) * l,
                                     (float(first + 2) + 0.5f) * l, (float(first + 3) + 0.5f) * l);
        auto axis = [&](float pa, float da) { return _mm_add_ps(_mm_set1_ps(pa), _mm_mul_ps(t, _mm_set1_ps(da))); };
        _mm_storeu_ps(out, interpolate4(locate4_at(cells, axis(p.x, d.x), axis(p.y, d.y), axis(p.z, d.z))));
        return;
      }
    }
#endif
    for (int j = 0; j < 4; ++j) out[j] = interpolate(cells.locate(p + ((float(first + j) + 0.5f) * l) * d));
  }
  // The same with the cells' constants in lanes (CellLanes, built once per run: the same bits).
  [[gnu::always_inline]] void sample4_along(const CellLanes& lanes, const glm::vec3& p, const glm::vec3& d, int first,
                                            float l, float out[4]) const {
#if defined(__SSE2__)
    if constexpr (kFourLaneVoxel<Voxel>) {
      if (cells.di == 1 && cells.offsets32) {
        const __m128 t = _mm_mul_ps(_mm_add_ps(_mm_cvtepi32_ps(_mm_add_epi32(_mm_set1_epi32(first), _mm_setr_epi32(0, 1, 2, 3))),
                                               _mm_set1_ps(0.5f)),
                                    _mm_set1_ps(l));
        auto axis = [&](float pa, float da) { return _mm_add_ps(_mm_set1_ps(pa), _mm_mul_ps(t, _mm_set1_ps(da))); };
        _mm_storeu_ps(out, interpolate4(locate4_at(lanes, axis(p.x, d.x), axis(p.y, d.y), axis(p.z, d.z))));
        return;
      }
    }
#endif
    (void)lanes;
    sample4_along(p, d, first, l, out);
  }
  // The six samples one at a time (cells outside the interior): the reference gradient4 is
  // tested against.
  glm::vec3 gradient_sampled(const glm::vec3& p) const {
    return 0.5f * glm::vec3(sample(p + glm::vec3(1, 0, 0)) - sample(p - glm::vec3(1, 0, 0)),
                            sample(p + glm::vec3(0, 1, 0)) - sample(p - glm::vec3(0, 1, 0)),
                            sample(p + glm::vec3(0, 0, 1)) - sample(p - glm::vec3(0, 0, 1)));
  }
};

}  // namespace rvx
