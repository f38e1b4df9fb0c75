#pragma once
// Trilinear sampling of the voxels in index space: plain data read by the per-sample loop.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <type_traits>
#if defined(__SSE2__)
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

  CellLocator() = default;
  explicit CellLocator(const glm::ivec3& dims)
      : nx(dims.x), ny(dims.y), nz(dims.z), stride_y(std::size_t(nx)),
        stride_z(std::size_t(nx) * std::size_t(ny)), di(nx > 1 ? 1 : 0),
        dj(ny > 1 ? stride_y : 0), dk(nz > 1 ? stride_z : 0), x_max(float(nx - 1)),
        y_max(float(ny - 1)), z_max(float(nz - 1)), i_max(std::max(nx - 2, 0)),
        j_max(std::max(ny - 2, 0)), k_max(std::max(nz - 2, 0)),
        offsets32(std::uint64_t(nx) * std::uint64_t(ny) * std::uint64_t(nz) <= std::uint64_t(UINT32_MAX)) {}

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

// Four positions, one per lane, located each exactly as CellLocator::locate does (same bits;
// the cells' offsets as 32-bit integers, needs CellLocator::offsets32). The offsets stay in
// 32-bit lanes: as 64-bit products, vectorised, they took about a fifth of a gradient's
// instructions (docs/measurements.md).
[[gnu::always_inline]] inline Cells4 locate4_at(const CellLocator& c, __m128 px, __m128 py, __m128 pz) {
  const __m128 zero = _mm_setzero_ps();
  auto axis = [&](__m128 p, float max_index, int max_cell, __m128& frac) {
    const __m128 x = _mm_min_ps(_mm_max_ps(p, zero), _mm_set1_ps(max_index));
    // min(int(x), max_cell) = int(min(x, max_cell)) for x >= 0: one conversion, no integer min
    // (SSE2 has none for 32-bit lanes).
    const __m128i i = _mm_cvttps_epi32(_mm_min_ps(x, _mm_set1_ps(float(max_cell))));
    frac = _mm_sub_ps(x, _mm_cvtepi32_ps(i));
    return i;
  };
  Cells4 r;
  const __m128i i = axis(px, c.x_max, c.i_max, r.fx);
  const __m128i j = axis(py, c.y_max, c.j_max, r.fy);
  const __m128i kk = axis(pz, c.z_max, c.k_max, r.fz);
  // k stride_z + j stride_y + i < 2^32 (offsets32), so the 32-bit lanes hold it whole.
  const __m128i base = _mm_add_epi32(_mm_add_epi32(mul_u32(kk, _mm_set1_epi32(int(std::uint32_t(c.stride_z)))),
                                                   mul_u32(j, _mm_set1_epi32(int(std::uint32_t(c.stride_y))))),
                                     i);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(r.base), base);
  return r;
}

// The positions o + mid_l d, mid_l = t0 + float(k + l) s + 0.5 s, of four consecutive samples.
[[gnu::always_inline]] inline void positions4(const glm::vec3& o, const glm::vec3& d, float t0, float s, int k,
                                              __m128& px, __m128& py, __m128& pz) {
  const __m128 kf = _mm_cvtepi32_ps(_mm_setr_epi32(k, k + 1, k + 2, k + 3));
  const __m128 mid = _mm_add_ps(_mm_add_ps(_mm_set1_ps(t0), _mm_mul_ps(kf, _mm_set1_ps(s))), _mm_set1_ps(0.5f * s));
  auto at = [&](float oa, float da) { return _mm_add_ps(_mm_set1_ps(oa), _mm_mul_ps(mid, _mm_set1_ps(da))); };
  px = at(o.x, d.x);
  py = at(o.y, d.y);
  pz = at(o.z, d.z);
}

[[gnu::always_inline]] inline Cells4 locate4(const CellLocator& c, const glm::vec3& o, const glm::vec3& d,
                                             float t0, float s, int k) {
  __m128 px, py, pz;
  positions4(o, d, t0, s, k, px, py, pz);
  return locate4_at(c, px, py, pz);
}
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
    using Pair = std::conditional_t<sizeof(Voxel) == 1, std::uint16_t, std::uint32_t>;
    auto pair = [&](int l, std::size_t offset) __attribute__((always_inline)) {
      Pair v;
      std::memcpy(&v, data + std::size_t(c.base[l]) + offset, sizeof(Pair));
      return int(v);
    };
    auto lerp_x = [&](std::size_t offset) __attribute__((always_inline)) {
      const __m128i v = _mm_setr_epi32(pair(0, offset), pair(1, offset), pair(2, offset), pair(3, offset));
      __m128i lo_i, hi_i;
      if constexpr (std::is_same_v<Voxel, std::uint8_t>) {
        lo_i = _mm_and_si128(v, _mm_set1_epi32(0xff));
        hi_i = _mm_srli_epi32(v, 8);
      } else if constexpr (std::is_same_v<Voxel, std::uint16_t>) {
        lo_i = _mm_and_si128(v, _mm_set1_epi32(0xffff));
        hi_i = _mm_srli_epi32(v, 16);
      } else {  // int16: sign-extended halves
        lo_i = _mm_srai_epi32(_mm_slli_epi32(v, 16), 16);
        hi_i = _mm_srai_epi32(v, 16);
      }
      const __m128 lo = _mm_cvtepi32_ps(lo_i), hi = _mm_cvtepi32_ps(hi_i);
      return _mm_add_ps(lo, _mm_mul_ps(_mm_sub_ps(hi, lo), c.fx));
    };
    const __m128 c00 = lerp_x(0), c10 = lerp_x(dj), c01 = lerp_x(dk), c11 = lerp_x(dk + dj);
    const __m128 c0 = _mm_add_ps(c00, _mm_mul_ps(_mm_sub_ps(c10, c00), c.fy));
    const __m128 c1 = _mm_add_ps(c01, _mm_mul_ps(_mm_sub_ps(c11, c01), c.fy));
    return _mm_add_ps(c0, _mm_mul_ps(_mm_sub_ps(c1, c0), c.fz));
  }
#endif

#if defined(__SSE2__)
  // gradient() with its six samples in two four-lane runs (8- and 16-bit voxels, di == 1): each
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
  // gradient4 of four positions at once (lane l: the position (px, py, pz)[l]), in six four-lane
  // runs, one per neighbour (p + x, p - x, p + y, ...), instead of two runs a gradient: each
  // lane adds the same +-1 and +-0 as gradient4's lanes, so every gradient has gradient4's bits.
  // The gradients' x, y and z components in lanes (gx, gy, gz).
  [[gnu::always_inline]] void gradients4(__m128 px, __m128 py, __m128 pz, __m128& gx, __m128& gy, __m128& gz) const
    requires kFourLaneVoxel<Voxel>
  {
    const __m128 one = _mm_set1_ps(1.f), minus = _mm_set1_ps(-1.f), zero = _mm_setzero_ps(),
                 nzero = _mm_set1_ps(-0.f), half = _mm_set1_ps(0.5f);
    auto at = [&](__m128 ax, __m128 ay, __m128 az) __attribute__((always_inline)) {
      return interpolate4(locate4_at(cells, _mm_add_ps(px, ax), _mm_add_ps(py, ay), _mm_add_ps(pz, az)));
    };
    gx = _mm_mul_ps(half, _mm_sub_ps(at(one, zero, zero), at(minus, nzero, nzero)));
    gy = _mm_mul_ps(half, _mm_sub_ps(at(zero, one, zero), at(nzero, minus, nzero)));
    gz = _mm_mul_ps(half, _mm_sub_ps(at(zero, zero, one), at(nzero, nzero, minus)));
  }
  // The same, one gradient per sample.
  [[gnu::always_inline]] void gradients4(__m128 px, __m128 py, __m128 pz, glm::vec3 out[4]) const
    requires kFourLaneVoxel<Voxel>
  {
    __m128 x, y, z;
    gradients4(px, py, pz, x, y, z);
    alignas(16) float gx[4], gy[4], gz[4];
    _mm_store_ps(gx, x);
    _mm_store_ps(gy, y);
    _mm_store_ps(gz, z);
    for (int l = 0; l < 4; ++l) out[l] = glm::vec3(gx[l], gy[l], gz[l]);
  }
#endif

  // Value at continuous index p; clamped to the edge voxels outside [0, n-1].
  float sample(const glm::vec3& p) const { return interpolate(cells.locate(p)); }

  // Central differences of the interpolated field, one voxel either side, per index unit.
  glm::vec3 gradient(const glm::vec3& p) const {
#if defined(__SSE2__)
    if constexpr (kFourLaneVoxel<Voxel>)
      if (cells.di == 1 && cells.offsets32) return gradient4(p);
#endif
    return gradient_scalar(p);
  }
  // sample() at p + (j l) d for j = 1, 2, 3 (the adaptive march's refined values), located and
  // interpolated in the lanes of locate4_at and interpolate4 where they apply (the same bits;
  // lane 3 repeats lane 2), else one at a time.
  [[gnu::always_inline]] void sample3_along(const glm::vec3& p, const glm::vec3& d, float l, float out[3]) const {
#if defined(__SSE2__)
    if constexpr (kFourLaneVoxel<Voxel>) {
      if (cells.di == 1 && cells.offsets32) {
        const __m128 jl = _mm_setr_ps(1.f * l, 2.f * l, 3.f * l, 3.f * l);
        auto axis = [&](float pa, float da) { return _mm_add_ps(_mm_set1_ps(pa), _mm_mul_ps(jl, _mm_set1_ps(da))); };
        float lanes[4];
        _mm_storeu_ps(lanes, interpolate4(locate4_at(cells, axis(p.x, d.x), axis(p.y, d.y), axis(p.z, d.z))));
        out[0] = lanes[0], out[1] = lanes[1], out[2] = lanes[2];
        return;
      }
    }
#endif
    for (int j = 0; j < 3; ++j) out[j] = interpolate(cells.locate(p + (float(j + 1) * l) * d));
  }
  // The six samples one at a time: the reference gradient4 is tested against.
  glm::vec3 gradient_scalar(const glm::vec3& p) const {
    return 0.5f * glm::vec3(sample(p + glm::vec3(1, 0, 0)) - sample(p - glm::vec3(1, 0, 0)),
                            sample(p + glm::vec3(0, 1, 0)) - sample(p - glm::vec3(0, 1, 0)),
                            sample(p + glm::vec3(0, 0, 1)) - sample(p - glm::vec3(0, 0, 1)));
  }
};

}  // namespace rvx
