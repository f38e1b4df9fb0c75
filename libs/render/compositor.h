#pragma once
// Merges one ray's volume samples and surface hits by t and accumulates front to back.
//
// The volume between entry t0 and exit t1 is cut into segments of the sample step s; each
// segment is classified once, at its midpoint. A surface hit inside a segment splits it: each
// part of length l gets the corrected opacity O' = 1 - (1 - O)^(l / s), so a homogeneous medium
// composites to the same total whatever surfaces lie inside it. Without correction the sample is
// composited whole at its midpoint, before or after the hit (the naive merge, kept to measure).
#include <cmath>
#include <cstdint>

#include "render/surface_methods.h"
#include "render/volume_sampler.h"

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
};

// The volume part of a ray in index space: p(t) = origin_idx + t * dir_idx for t in [t0, t1].
struct VolumeSpan {
  glm::vec3 origin_idx;
  glm::vec3 dir_idx;
  float t0 = 0.f, t1 = -1.f;  // empty when t1 <= t0
};

inline float corrected_opacity(float step_alpha, float fraction) {
  return 1.f - std::pow(1.f - step_alpha, fraction);
}

template <class Voxel>
RayAccumulator composite_ray(const VolumeSampler<Voxel>* sampler, const VolumeSpan& span,
                             const HitList& hits, const CompositeParams& p,
                             CompositeCounters& counters) {
  RayAccumulator acc;
  int h = 0;
  const int n = hits.count;
  auto surface = [&](int i) {
    const glm::vec4& c = p.mesh_rgba[p.mesh_of_face[hits.hits[i].face]];
    acc.add(glm::vec3(c), c.a);
  };
  auto done = [&] { return acc.alpha >= p.ert_threshold; };

  if (sampler && span.t1 > span.t0) {
    while (h < n && hits.hits[h].t < span.t0) {
      surface(h++);
      if (done()) return ++counters.rays_terminated_early, acc;
    }
    const float s = p.step_mm, inv_s = 1.f / s;
    const int segments = int(std::ceil((span.t1 - span.t0) * inv_s));
    for (int k = 0; k < segments; ++k) {
      const float seg_start = span.t0 + float(k) * s;
      const float seg_end = std::min(seg_start + s, span.t1);
      const float len = seg_end - seg_start;
      const float mid = seg_start + 0.5f * len;
      const glm::vec4& c = p.lut->lookup(sampler->sample(span.origin_idx + mid * span.dir_idx));
      ++counters.samples;
      const glm::vec3 rgb(c);
      if (h < n && hits.hits[h].t < seg_end) {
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
      } else if (c.a > 0.f) {
        acc.add(rgb, len < s ? corrected_opacity(c.a, len * inv_s) : c.a);
      }
      if (done()) {
        if (k + 1 < segments || h < n) ++counters.rays_terminated_early;
        return acc;
      }
    }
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

}  // namespace rvx
