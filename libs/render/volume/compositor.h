#pragma once
// Merges one ray's volume samples and surface hits by t and accumulates front to back.
//
// The volume between entry t0 and exit t1 is cut into segments of the sample step s; each
// segment is classified once, at its midpoint. A surface hit inside a segment splits it: each
// part of length l gets the corrected opacity O' = 1 - (1 - O)^(l / s), so a homogeneous medium
// composites to the same total whatever surfaces lie inside it. Without correction the sample is
// composited whole at its midpoint, before or after the hit (the naive merge, kept to measure).
//
// Empty-space skipping passes over samples in bricks the classification makes transparent
// (they would add exactly nothing), jumping to the brick's exit when no surface lies between.
// Early termination stops once the accumulated opacity reaches the threshold: what is left
// could change the pixel by at most 1 - threshold per channel. The stopped ray is closed with
// its mean colour (colour / alpha, alpha 1), an estimate of what lies behind whose error has
// the same bound and is much smaller behind homogeneous tissue (ert_mean_fill).
#include <cmath>
#include <cstdint>
#include <limits>

#include "render/surface/hits.h"
#include "render/volume/classification_lut.h"
#include "render/volume/empty_space.h"
#include "render/volume/label_classifier.h"
#include "render/volume/shading.h"
#include "render/volume/volume_sampler.h"

namespace rvx {

struct RayAccumulator {
  glm::vec3 color{0.f};  // premultiplied
  float alpha = 0.f;
  void add(const glm::vec3& rgb, float a) {
    const float w = (1.f - alpha) * a;
    color += w * rgb;
    alpha += w;
  }
};

struct CompositeCounters {
  std::uint64_t samples = 0;
  std::uint64_t samples_skipped = 0;
  std::uint64_t rays_terminated_early = 0;
};

// Frame-constant inputs of the per-ray loop.
struct CompositeParams {
  const ClassificationLut* lut = nullptr;
  const glm::vec4* mesh_rgba = nullptr;          // per mesh
  const std::uint32_t* mesh_of_face = nullptr;  // per face
  float step_mm = 1.f;
  float ert_threshold = 0.99f;  // >= 1: no early termination
  bool opacity_correction = true;
  bool ert_mean_fill = true;  // see RenderSettings::ert_mean_fill
  const EmptySpaceView* ess = nullptr;  // null: no empty-space skipping
  // Shading (off unless `shading`): volume normals from the gradient, meshes from face normals.
  bool shading = false;
  PhongParams phong;
  glm::mat3 gradient_to_world{1.f};      // index-space gradient -> world (inverse transpose)
  const glm::vec3* face_normal = nullptr;  // per face, unit, world
};

// The volume part of a ray in index space: p(t) = origin_idx + t * dir_idx for t in [t0, t1].
struct VolumeSpan {
  glm::vec3 origin_idx;
  glm::vec3 dir_idx;
  float t0 = 0.f, t1 = -1.f;  // empty when t1 <= t0
  glm::vec3 dir_world{0.f, 1.f, 0.f};  // the ray's direction, for shading
};

// Samples after one in an occupied brick that skip the brick test (see composite_volume); about
// half the samples a ray takes through a 4-cell brick at the default step.
inline constexpr int kUncheckedAfterOccupied = 3;

inline float corrected_opacity(float step_alpha, float fraction) {
  return 1.f - std::pow(1.f - step_alpha, fraction);
}

// Sample models: where a sample's classified colour comes from. Concrete types, one per
// instantiation of composite_volume, so the per-sample loop has no virtual call.
template <class Voxel>
struct TableModel {
  using voxel_type = Voxel;
  const VolumeSampler<Voxel>* sampler;
  const ClassificationLut* lut;
  glm::vec4 classify(const SampleCell& c) const { return lut->lookup(sampler->interpolate(c)); }
};

template <class Voxel>
struct LabelModel {
  using voxel_type = Voxel;
  const VolumeSampler<Voxel>* sampler;
  LabelLookup labels;
  glm::vec4 classify(const SampleCell& c) const {
    return labels.classify(sampler->cells, c, sampler->interpolate(c));
  }
};

template <class Model>
RayAccumulator composite_volume(const Model* model, const VolumeSpan& span, const HitList& hits,
                                const CompositeParams& p, CompositeCounters& counters) {
  RayAccumulator acc;
  int h = 0;
  const int n = hits.count;
  auto surface = [&](int i) {
    const std::uint32_t face = hits.hits[i].face;
    const glm::vec4& c = p.mesh_rgba[p.mesh_of_face[face]];
    if (p.shading && p.face_normal)
      acc.add(p.phong.shade(glm::vec3(c), glm::dot(p.face_normal[face], span.dir_world)), c.a);
    else
      acc.add(glm::vec3(c), c.a);
  };
  auto done = [&] {
    if (acc.alpha < p.ert_threshold) return false;
    if (p.ert_mean_fill && acc.alpha < 1.f) {
      acc.color /= acc.alpha;
      acc.alpha = 1.f;
    }
    return true;
  };

  if (model && span.t1 > span.t0) {
    while (h < n && hits.hits[h].t < span.t0) {
      surface(h++);
      if (done()) return ++counters.rays_terminated_early, acc;
    }
    const auto& sampler = *model->sampler;
    // The per-sample loop works on locals: the counters are 64-bit stores through a reference,
    // which the compiler must assume may alias the 64-bit strides of the sampler and the
    // parameters, so with them in memory every sample reloaded the frame constants.
    const glm::vec3 o = span.origin_idx, d = span.dir_idx;
    const float t0 = span.t0, t1 = span.t1;
    const float s = p.step_mm, inv_s = 1.f / s;
    const EmptySpaceView* const ess = p.ess;
    const bool shading = p.shading;
    std::uint64_t samples = 0, skipped = 0;
    auto flush = [&] {
      counters.samples += samples;
      counters.samples_skipped += skipped;
    };
    const int segments = int(std::ceil((t1 - t0) * inv_s));
    const glm::dvec3 o_idx(o), d_idx(d), inv_d = 1.0 / d_idx;
    const double inv_s_d = 1.0 / double(s);
    // Passes over the empty bricks from segment k (whose sample lies in one) to as far as they
    // and the next hit allow; returns the last segment passed.
    auto skip_empty = [&](int k, const SampleCell& cell) {
      // Segments k+1..last lie in this brick (mid before its exit) and end before the next
      // hit; one segment of slack either way for rounding (also of the products by 1 / s).
      // They would add nothing.
      //   last = min(floor(x_exit) - 1, floor(x_hit) - 2, segments - 1)
      //        = floor(min(x_exit, x_hit - 1, segments)) - 1   (floor is monotone),
      // one truncation where x >= 0 (without SSE4.1 each std::floor is a branchy sequence, and
      // this runs at every brick visit); x < 0 means no jump either way.
      ++skipped;
      const double exit = ess->exit_t(cell, o_idx, d_idx, inv_d);
      const double next_hit = h < n ? double(hits.hits[h].t) : std::numeric_limits<double>::infinity();
      const double x_exit = (exit - t0) * inv_s_d - 0.5;
      const double x_hit = (next_hit - t0) * inv_s_d - 1.0;
      const double x = std::min({x_exit, x_hit, double(segments)});
      if (!(x >= 0.0)) return k;
      const int last = int(x) - 1;
      if (last <= k) return k;
      skipped += std::uint64_t(last - k);
      return last;
    };
    for (int k = 0; k < segments; ++k) {
      if (!shading) {
        // The common case in a loop of its own: full-length segments holding no surface hit,
        // unshaded. It computes exactly what the general body below does for them, without
        // that body's per-segment tests for hits, partial length and shading.
        // The accumulator, the counter and the frame constants live in locals here (not in
        // `acc`, which the lambdas capture by reference and so keep in memory).
        const float next_hit_t = h < n ? hits.hits[h].t : std::numeric_limits<float>::infinity();
        const CellLocator cells = sampler.cells;
        const float ert = p.ert_threshold;
#if defined(__SSE2__)
        // Colour in one vector (lane 3 unused), alpha broadcast in another, the sample's opacity
        // taken by a shuffle (glm's vec4 code moved each sample's colour through memory and
        // general registers to reach its alpha).
        __m128 color = _mm_setr_ps(acc.color.r, acc.color.g, acc.color.b, 0.f);
        __m128 alpha_v = _mm_set1_ps(acc.alpha);
        const __m128 one = _mm_set1_ps(1.f);
#else
        glm::vec3 color = acc.color;
        float alpha = acc.alpha;
#endif
        std::uint64_t classified = 0;
        bool stopped = false;
        // After a sample in an occupied brick the next kUncheckedAfterOccupied samples are
        // classified without looking at the bricks: a sample in an empty brick has opacity 0 and
        // adds exactly nothing, so only the skipping is delayed (by at most that many samples
        // where the ray leaves the tissue), while most samples save the brick lookup.
        int unchecked = 0;
        // RayAccumulator::add, term for term; true when the ray is to stop. Opacity 0 adds
        // exactly nothing, see below.
        auto accumulate = [&](const glm::vec4& c) {
#if defined(__SSE2__)
          const __m128 cv = _mm_loadu_ps(&c.r);
          const __m128 w = _mm_mul_ps(_mm_sub_ps(one, alpha_v), _mm_shuffle_ps(cv, cv, _MM_SHUFFLE(3, 3, 3, 3)));
          color = _mm_add_ps(color, _mm_mul_ps(w, cv));
          alpha_v = _mm_add_ps(alpha_v, w);
          return !(_mm_cvtss_f32(alpha_v) < ert);
#else
          const float w = (1.f - alpha) * c.a;
          color += w * glm::vec3(c);
          alpha += w;
          return !(alpha < ert);
#endif
        };
#if defined(__SSE2__)
        const bool batch4 = cells.di == 1;  // the pair loads of interpolate4
#endif
        for (; k + 1 < segments; ++k) {
#if defined(__SSE2__)
          if constexpr (std::is_same_v<Model, TableModel<typename Model::voxel_type>> &&
                        kFourLaneVoxel<typename Model::voxel_type>) {
            // Four samples at once where segments k..k+3 are full and hit-free and sample k is
            // due for its brick test (the next three go unchecked anyway): located, interpolated
            // and looked up in four lanes with the scalar path's arithmetic, the brick tested on
            // lane 0, then composited one by one, so the result is bitwise the scalar path's.
            if (batch4 && unchecked == 0 && k + 4 < segments && next_hit_t >= (t0 + float(k + 3) * s) + s) {
              const Cells4 c4 = locate4(cells, o, d, t0, s, k);
              if (ess) {
                const SampleCell cell0{c4.base[0], c4.i0, c4.j0, c4.k0, 0.f, 0.f, 0.f};  // brick only
                if (ess->empty(cell0)) {
                  k = skip_empty(k, cell0);
                  continue;
                }
              }
              std::uint32_t index[4];
              model->lut->index4(sampler.interpolate4(c4), index);
              int l = 0;
              while (l < 4 && !accumulate(model->lut->rgba_step[index[l]])) ++l;
              classified += std::uint64_t(std::min(l + 1, 4));
              if (l < 4) {
                k += l;
                stopped = true;
                break;
              }
              k += 3;
              continue;
            }
          }
#endif
          const float seg_start = t0 + float(k) * s;
          if (!(next_hit_t >= seg_start + s)) break;  // a hit in this segment (or a NaN t)
          const float mid = seg_start + 0.5f * s;
          const SampleCell cell = cells.locate(o + mid * d);
          if (ess) {
            if (unchecked > 0) {
              --unchecked;
            } else if (ess->empty(cell)) {
              k = skip_empty(k, cell);
              continue;
            } else {
              unchecked = kUncheckedAfterOccupied;
            }
          }
          ++classified;
          if (accumulate(model->classify(cell))) {
            stopped = true;
            break;
          }
        }
#if defined(__SSE2__)
        alignas(16) float lanes[4];
        _mm_store_ps(lanes, color);
        acc.color = {lanes[0], lanes[1], lanes[2]};
        acc.alpha = _mm_cvtss_f32(alpha_v);
#else
        acc.color = color;
        acc.alpha = alpha;
#endif
        samples += classified;
        if (stopped) {
          done();  // closes the ray (mean fill)
          flush();
          ++counters.rays_terminated_early;  // k + 1 < segments: samples were left
          return acc;
        }
        if (k == segments) break;
      }
      const float seg_start = t0 + float(k) * s;
      // Only the last segment is short; deciding by index keeps rounding in seg_start + s from
      // making every segment "partial" (and paying a pow for it).
      const bool last_segment = k + 1 == segments;
      const float seg_end = last_segment ? t1 : seg_start + s;
      const float len = last_segment ? t1 - seg_start : s;
      const float mid = seg_start + 0.5f * len;
      const glm::vec3 pos = o + mid * d;
      const SampleCell cell = sampler.cells.locate(pos);
      const bool hit_here = h < n && hits.hits[h].t < seg_end;
      glm::vec4 c(0.f);
      if (ess && ess->empty(cell)) {
        if (!hit_here) {
          k = skip_empty(k, cell);
          continue;  // no hit, no opacity: the accumulator and the termination test are unchanged
        }
        ++skipped;
      } else {
        c = model->classify(cell);
        ++samples;
      }
      glm::vec3 rgb(c);
      if (shading && c.a > 0.f) {
        const glm::vec3 g = p.gradient_to_world * sampler.gradient(pos);
        const float g_len = glm::length(g);
        if (g_len > 1e-6f) rgb = p.phong.shade(rgb, glm::dot(g, span.dir_world) / g_len);
      }
      if (hit_here) {
        if (p.opacity_correction) {
          float cur = seg_start;
          while (h < n && hits.hits[h].t < seg_end) {
            const float part = hits.hits[h].t - cur;
            if (part > 0.f && c.a > 0.f) acc.add(rgb, corrected_opacity(c.a, part * inv_s));
            surface(h);
            cur = std::max(cur, hits.hits[h].t);
            ++h;
          }
          const float rest = seg_end - cur;
          if (rest > 0.f && c.a > 0.f) acc.add(rgb, corrected_opacity(c.a, rest * inv_s));
        } else {
          while (h < n && hits.hits[h].t < mid) surface(h++);
          acc.add(rgb, len < s ? corrected_opacity(c.a, len * inv_s) : c.a);
          while (h < n && hits.hits[h].t < seg_end) surface(h++);
        }
      } else {
        // No branch on the sample's opacity: it flips at every tissue boundary, so it was
        // mispredicted often, and adding opacity 0 changes neither colour nor alpha (w = 0).
        acc.add(rgb, len < s ? corrected_opacity(c.a, len * inv_s) : c.a);
      }
      if (done()) {
        flush();
        if (k + 1 < segments || h < n) ++counters.rays_terminated_early;
        return acc;
      }
    }
    flush();
  }
  while (h < n) {
    surface(h++);
    if (done()) {
      if (h < n) ++counters.rays_terminated_early;
      return acc;
    }
  }
  return acc;
}

// The classification-table case (no labels), as the caster and tests call it.
template <class Voxel>
RayAccumulator composite_ray(const VolumeSampler<Voxel>* sampler, const VolumeSpan& span,
                             const HitList& hits, const CompositeParams& p, CompositeCounters& counters) {
  if (!sampler) return composite_volume<TableModel<Voxel>>(nullptr, span, hits, p, counters);
  const TableModel<Voxel> model{sampler, p.lut};
  return composite_volume(&model, span, hits, p, counters);
}

}  // namespace rvx
