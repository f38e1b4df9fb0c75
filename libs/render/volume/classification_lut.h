#pragma once
// The classification table baked for one sample step: the transfer function sampled at `size`
// values, opacity converted from "per unit distance" to "per step", read once per sample.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <glm/glm.hpp>

#include "scene/classification.h"

namespace rvx {

// Adaptive classification leaves to point samples the bends of table intervals whose opacity
// stays below this per step: a stretch between two samples there adds at most that opacity, and
// the point samples' error on it is a small part of it. On the demo (256x256) it halves the
// pairs refined at 1/2 voxel (the scalp's faint 0-0.01/mm ramps). Transparent intervals are
// faint at every step.
inline constexpr double kFaintPieceOpacity = 0.02;
// Adaptive classification also refines between two samples on one piece of the table whose
// opacities per step differ by more than this: where the opacity changes fast along the ray (a
// bone shell's ramp crossed in one step) the point samples' midpoint rule is furthest off
// (docs/classification.md).
inline constexpr float kAdaptiveOpacityChange = 0.02f;

// Transfer function sampled at `size` values over its control-point range; alpha already
// converted from "per unit distance" to "per sample step".
struct ClassificationLut {
  float lo = 0.f, scale = 0.f;
  // rgb, opacity of one full step; one entry more than the table's size: the transparent entry
  // that NaN samples get (a NaN voxel, or +inf and -inf interpolated together).
  std::vector<glm::vec4> rgba_step;
  // opaque_before[i]: entries before i with opacity > 0; answers "transparent over a value range"
  // in O(1) for empty-space skipping.
  std::vector<std::uint32_t> opaque_before;
  float last_index = 0.f;  // size - 1, the clamp bound of index()
  // piece[i]: the control-point interval of the table entry i lies in (by the count of control
  // points at or below its value), consecutive faint intervals (kFaintPieceOpacity) counted as
  // one. The table is linear between control points, so two samples whose entries have the same
  // piece see no bend of it between them, or only bends of a faint one (adaptive classification
  // refines between samples with different pieces).
  std::vector<std::uint16_t> piece;
  // Adaptive classification's sub-samples: sub_t4[i] = sqrt(sqrt(1 - a)), the transmittance of a
  // quarter step of entry i, and sub_t8[i] = sqrt(sub_t4[i]), of an eighth (the same float
  // operations composite_sub4 did per sub-sample, baked: the same bits, and no square roots on
  // the stretch's dependency chain).
  std::vector<float> sub_t4, sub_t8;
  ClassificationLut() = default;
  ClassificationLut(const TransferFunction& tf, double step_mm, int size = 4096);

  // min(max(.)) as in CellLocator::locate; the bound is kept since this runs per sample. f lies
  // in [0, size], so the 32-bit conversion is exact; float -> 64-bit unsigned needs a compare and
  // branch per call on x86-64. NaN fails every comparison and goes to the transparent entry
  // (without the test, min/max pass it through and the conversion indexes far outside).
  std::size_t index(float value) const {
    const float f = (value - lo) * scale + 0.5f;
    const float g = f == f ? std::min(std::max(f, 0.f), last_index) : last_index + 1.f;
    return std::size_t(std::uint32_t(std::int32_t(g)));
  }
  const glm::vec4& lookup(float value) const { return rgba_step[index(value)]; }
#if defined(__SSE2__)
  // index() of four values, lane by lane.
  [[gnu::always_inline]] void index4(__m128 value, std::uint32_t out[4]) const { index4(Lanes(*this), value, out); }

  // The table's constants of index4 in lanes, for a loop that takes many groups of four.
  struct Lanes {
    __m128 lo, scale, half, last, transparent;
    explicit Lanes(const ClassificationLut& t)
        : lo(_mm_set1_ps(t.lo)), scale(_mm_set1_ps(t.scale)), half(_mm_set1_ps(0.5f)), last(_mm_set1_ps(t.last_index)),
          transparent(_mm_set1_ps(t.last_index + 1.f)) {}
  };
  [[gnu::always_inline]] static void index4(const Lanes& t, __m128 value, std::uint32_t out[4]) {
    const __m128 f =
        _mm_min_ps(_mm_max_ps(_mm_add_ps(_mm_mul_ps(_mm_sub_ps(value, t.lo), t.scale), t.half), _mm_setzero_ps()), t.last);
    // maxps turns NaN into 0; such lanes take the transparent entry instead, as in index().
    const __m128 ordered = _mm_cmpord_ps(value, value);
    const __m128 g = _mm_or_ps(_mm_and_ps(ordered, f), _mm_andnot_ps(ordered, t.transparent));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_cvttps_epi32(g));
  }
  // index4 of four finite values (interpolated 8- or 16-bit voxels, never NaN: the transparent
  // entry's blend is not needed) as byte offsets into rgba_step (index * sizeof(glm::vec4)), for
  // the point march: one shift of the lanes instead of a scaled address per sample.
  [[gnu::always_inline]] static __m128i byte_offsets4_finite(const Lanes& t, __m128 value) {
    const __m128 f =
        _mm_min_ps(_mm_max_ps(_mm_add_ps(_mm_mul_ps(_mm_sub_ps(value, t.lo), t.scale), t.half), _mm_setzero_ps()), t.last);
    static_assert(sizeof(glm::vec4) == 16);
    return _mm_slli_epi32(_mm_cvttps_epi32(f), 4);
  }
#else
  struct Lanes {
    explicit Lanes(const ClassificationLut&) {}
  };
#endif

  // index() of four values in an array with the table's constants in lanes.
  [[gnu::always_inline]] void index4(const Lanes& t, const float value[4], std::uint32_t out[4]) const {
#if defined(__SSE2__)
    index4(t, _mm_loadu_ps(value), out);
#else
    (void)t;
    for (int l = 0; l < 4; ++l) out[l] = std::uint32_t(index(value[l]));
#endif
  }
  // index() of four values in an array (index4 where SSE2 is compiled in).
  [[gnu::always_inline]] void index4(const float value[4], std::uint32_t out[4]) const {
#if defined(__SSE2__)
    index4(_mm_loadu_ps(value), out);
#else
    for (int l = 0; l < 4; ++l) out[l] = std::uint32_t(index(value[l]));
#endif
  }

  // Adaptive classification's sub-samples: the entries index[0..3] as four consecutive samples of
  // 1/n of the step (n = 8 when `eighth`, else 4; opacity 1 - (1 - a)^(1/n) from the step's a),
  // composited front to back behind (rgb, transmittance), which they update. One code path for
  // every voxel type (four lanes where SSE2 is compiled in), so every volume type gets the same
  // bits.
  [[gnu::always_inline]] void composite_sub4(const std::uint32_t index[4], bool eighth, glm::vec3& rgb,
                                             float& transmittance) const {
    composite_sub4(index, eighth ? sub_t8.data() : sub_t4.data(), rgb, transmittance);
  }
  // The same with the sub-samples' transmittance table chosen (sub_t4 or sub_t8).
  [[gnu::always_inline]] void composite_sub4(const std::uint32_t index[4], const float* sub_t, glm::vec3& rgb,
                                             float& transmittance) const {
#if defined(__SSE2__)
    const __m128 c0 = _mm_loadu_ps(&rgba_step[index[0]].r), c1 = _mm_loadu_ps(&rgba_step[index[1]].r),
                 c2 = _mm_loadu_ps(&rgba_step[index[2]].r), c3 = _mm_loadu_ps(&rgba_step[index[3]].r);
    const __m128 one = _mm_set1_ps(1.f);
    // Each sub-sample's transmittance (1 - a)^(1/n), from the table.
    const __m128 t = _mm_setr_ps(sub_t[index[0]], sub_t[index[1]], sub_t[index[2]], sub_t[index[3]]);
    // Transmittance in front of each (exclusive prefix products: 1, t0, t0 t1, t0 t1 t2), times
    // the ray's so far.
    auto shift = [&](__m128 x, int lanes) {  // x moved up by `lanes`, ones shifted in
      const __m128 ones_low = lanes == 1 ? _mm_castsi128_ps(_mm_slli_si128(_mm_castps_si128(x), 4))
                                         : _mm_castsi128_ps(_mm_slli_si128(_mm_castps_si128(x), 8));
      const __m128 mask = lanes == 1 ? _mm_castsi128_ps(_mm_setr_epi32(-1, 0, 0, 0)) : _mm_castsi128_ps(_mm_setr_epi32(-1, -1, 0, 0));
      return _mm_or_ps(ones_low, _mm_and_ps(mask, one));
    };
    const __m128 s1 = shift(t, 1);
    const __m128 s2 = _mm_mul_ps(s1, shift(s1, 1));
    const __m128 before = _mm_mul_ps(_mm_mul_ps(s2, shift(s1, 2)), _mm_set1_ps(transmittance));
    const __m128 w = _mm_mul_ps(before, _mm_sub_ps(one, t));
    const __m128 sum = _mm_add_ps(
        _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(w, w, _MM_SHUFFLE(0, 0, 0, 0)), c0), _mm_mul_ps(_mm_shuffle_ps(w, w, _MM_SHUFFLE(1, 1, 1, 1)), c1)),
        _mm_add_ps(_mm_mul_ps(_mm_shuffle_ps(w, w, _MM_SHUFFLE(2, 2, 2, 2)), c2), _mm_mul_ps(_mm_shuffle_ps(w, w, _MM_SHUFFLE(3, 3, 3, 3)), c3)));
    alignas(16) float out[4], last[4];
    _mm_store_ps(out, sum);
    _mm_store_ps(last, _mm_mul_ps(before, t));
    rgb += glm::vec3(out[0], out[1], out[2]);
    transmittance = last[3];
#else
    for (int j = 0; j < 4; ++j) {
      const glm::vec4& c = rgba_step[index[j]];
      const float t = sub_t[index[j]];
      rgb += (transmittance * (1.f - t)) * glm::vec3(c);
      transmittance *= t;
    }
#endif
  }

  // True when every value in [vlo, vhi] classifies to opacity 0, both point-sampled (the
  // nearest entry) and pre-integrated (the two entries around a value, see preintegration.h):
  // the range maps onto the entries [floor(f(vlo)), ceil(f(vhi))], f the continuous index. The
  // range is widened by a few float ulps because trilinear interpolation of float voxels can
  // overshoot them by that.
  bool transparent(float vlo, float vhi) const {
    const float slack_lo = 4e-6f * std::abs(vlo) + 1e-30f, slack_hi = 4e-6f * std::abs(vhi) + 1e-30f;
    auto continuous = [&](float v) { return std::min(std::max((v - lo) * scale, 0.f), last_index); };
    const float flo = continuous(vlo - slack_lo), fhi = continuous(vhi + slack_hi);
    if (!(flo <= fhi)) return false;  // NaN in the range: nothing is known
    const std::uint32_t a = std::uint32_t(flo);
    std::uint32_t b = std::uint32_t(fhi);
    b += float(b) < fhi;
    return opaque_before[b + 1] == opaque_before[a];
  }
  // Identifies what empty-space skipping depends on: where the table is transparent.
  std::uint64_t transparency_key() const;
};

}  // namespace rvx
