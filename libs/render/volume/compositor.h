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
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "render/surface/hits.h"
#include "render/volume/accumulator.h"
#include "render/volume/classification_lut.h"
#include "render/volume/empty_space.h"
#include "render/volume/four_samples.h"
#include "render/volume/label_classifier.h"
#include "render/volume/shading.h"
#include "render/volume/volume_sampler.h"

namespace rvx {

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
  // Every segment through composite_segment, one sample at a time: the reference the fast runs
  // (four lanes, registers, shading inside the run) are tested against bit for bit.
  bool reference_path = false;
};

// The volume part of a ray in index space: p(t) = origin_idx + t * dir_idx for t in [t0, t1].
struct VolumeSpan {
  glm::vec3 origin_idx;
  glm::vec3 dir_idx;
  float t0 = 0.f, t1 = -1.f;  // empty when t1 <= t0
  glm::vec3 dir_world{0.f, 1.f, 0.f};  // the ray's direction, for shading
};

// Samples after one in an occupied brick that skip the brick test (see composite_hit_free_run);
// about half the samples a ray takes through a 4-cell brick at the default step.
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

namespace compositing {

// The ray's surface hits, taken in order of t.
struct HitCursor {
  const SurfaceHit* hits;
  int count;
  int next = 0;
  bool more() const { return next < count; }
  // The next hit's t, or +infinity when there is none.
  float next_t() const { return next < count ? hits[next].t : std::numeric_limits<float>::infinity(); }
};

// The segments of one ray's volume span, as locals of their own: the per-sample loop reads them
// from registers (read through CompositeParams, they would be reloaded after every 64-bit
// counter store, which the compiler must assume may alias them).
struct Segments {
  glm::vec3 o, d;  // index-space origin and direction
  float t0, t1;    // the span
  float s, inv_s;  // the step and its inverse
  int count;       // ceil((t1 - t0) / s); only the last one can be shorter than s
  // The same in double, for the brick exits.
  glm::dvec3 o_idx, d_idx, inv_d;
  double inv_s_d;

  Segments(const VolumeSpan& span, float step)
      : o(span.origin_idx), d(span.dir_idx), t0(span.t0), t1(span.t1), s(step), inv_s(1.f / step),
        count(int(std::ceil((span.t1 - span.t0) * inv_s))), o_idx(span.origin_idx), d_idx(span.dir_idx),
        inv_d(1.0 / d_idx), inv_s_d(1.0 / double(step)) {}

  float start(int k) const { return t0 + float(k) * s; }
};

// Samples classified and passed over, kept in locals during the march and added to the
// frame's counters once per ray.
struct MarchCounts {
  std::uint64_t samples = 0, skipped = 0;
  void flush(CompositeCounters& c) const {
    c.samples += samples;
    c.samples_skipped += skipped;
  }
};

// Early termination: true once the ray's opacity reaches the threshold, the ray then closed with
// its mean colour when ert_mean_fill.
inline bool terminates(RayAccumulator& acc, const CompositeParams& p) {
  if (acc.alpha < p.ert_threshold) return false;
  if (p.ert_mean_fill && acc.alpha < 1.f) {
    acc.color /= acc.alpha;
    acc.alpha = 1.f;
  }
  return true;
}

// One surface hit: the face's mesh colour and opacity, shaded by the face normal when shading.
// Out of line: it has several callers on the rarer paths, and inlined copies grow the general
// segment step around the gradient's calls (more registers to save there).
[[gnu::noinline]] inline void composite_surface(const SurfaceHit& hit, const CompositeParams& p, const glm::vec3& dir_world,
                              RayAccumulator& acc) {
  const glm::vec4& c = p.mesh_rgba[p.mesh_of_face[hit.face]];
  if (p.shading && p.face_normal)
    acc.add(p.phong.shade(glm::vec3(c), glm::dot(p.face_normal[hit.face], dir_world)), c.a);
  else
    acc.add(glm::vec3(c), c.a);
}

// The surface hits before `t` (all that are left for t = +infinity); true when the ray
// terminated.
[[gnu::always_inline]] inline bool composite_surfaces_before(float t, HitCursor& hits, const CompositeParams& p,
                                      const glm::vec3& dir_world, RayAccumulator& acc) {
  while (hits.more() && hits.hits[hits.next].t < t) {
    composite_surface(hits.hits[hits.next++], p, dir_world, acc);
    if (terminates(acc, p)) return true;
  }
  return false;
}

// Empty-space skip from segment k, whose sample lies in an empty brick (`cell`): the last
// segment that is certainly empty too, as far as the bricks and the next hit allow. Segments
// k+1..last lie in the empty cube around the brick (midpoint before its exit) and end before the
// next hit, with one segment of slack either way for rounding (also of the products by 1 / s):
//   last = min(floor(x_exit) - 1, floor(x_hit) - 2, segments - 1)
//        = floor(min(x_exit, x_hit - 1, segments)) - 1   (floor is monotone),
// one truncation where x >= 0 (without SSE4.1 each std::floor is a branchy sequence, and this
// runs at every brick visit); x < 0 means no jump either way. Counts k..last as skipped.
[[gnu::always_inline]] inline int skip_empty_bricks(const Segments& seg, const EmptySpaceView& ess,
                                                    const SampleCell& cell, int k, double next_hit_t,
                                                    std::uint64_t& skipped) {
  ++skipped;
  const double exit = ess.exit_t(cell, seg.o_idx, seg.d_idx, seg.inv_d);
  const double x_exit = (exit - seg.t0) * seg.inv_s_d - 0.5;
  const double x_hit = (next_hit_t - seg.t0) * seg.inv_s_d - 1.0;
  const double x = std::min({x_exit, x_hit, double(seg.count)});
  if (!(x >= 0.0)) return k;
  const int last = int(x) - 1;
  if (last <= k) return k;
  skipped += std::uint64_t(last - k);
  return last;
}

// Where a march step ended: the last segment it consumed, and whether the ray terminated there.
struct StepEnd {
  int last;
  bool terminated;
};

// The common case from segment k: full-length segments holding no surface hit, composited in
// registers (RunAccumulator), four at a time where FourSamples applies, lit inside the run when
// Shaded. It computes exactly what composite_segment does for them, without that step's tests
// for hits and partial length. Stops before the last segment or one holding a hit (`next_hit_t`),
// or when the ray terminates (`last`: the segment that terminated it).
// A classified sample's colour lit by the gradient at `pos` (p.shading), exactly as
// composite_segment lights it; transparent samples are not lit (they add nothing).
template <class Sampler>
[[gnu::always_inline]] inline glm::vec4 lit(const Sampler& sampler, const CompositeParams& p, const glm::vec3& dir_world,
                                            const glm::vec3& pos, glm::vec4 c) {
  if (c.a > 0.f) {
    const glm::vec3 g = p.gradient_to_world * sampler.gradient(pos);
    const float g_len = glm::length(g);
    if (g_len > 1e-6f) c = glm::vec4(p.phong.shade(glm::vec3(c), glm::dot(g, dir_world) / g_len), c.a);
  }
  return c;
}

template <bool Shaded, class Model>
[[gnu::always_inline]] inline StepEnd composite_hit_free_run(const Model& model, const Segments& seg,
                                                             const CompositeParams& p, const glm::vec3& dir_world,
                                                             float next_hit_t, int k, RayAccumulator& acc,
                                                             MarchCounts& counts) {
  const auto& sampler = *model.sampler;
  const CellLocator cells = sampler.cells;
  const EmptySpaceView* const ess = p.ess;
  const float ert = p.ert_threshold;
  const glm::vec3 o = seg.o, d = seg.d;
  const float t0 = seg.t0, s = seg.s;
  const int segments = seg.count;
  constexpr bool table_model = std::is_same_v<Model, TableModel<typename Model::voxel_type>>;
  const bool four = table_model && FourSamples::available && FourSamples::takes(sampler);
  RunAccumulator run(acc);
  std::uint64_t classified = 0;
  bool stopped = false;
  // After a sample in an occupied brick the next kUncheckedAfterOccupied samples are classified
  // without looking at the bricks: a sample in an empty brick has opacity 0 and adds exactly
  // nothing, so only the skipping is delayed (by at most that many samples where the ray leaves
  // the tissue), while most samples save the brick lookup.
  int unchecked = 0;
  for (; k + 1 < segments; ++k) {
    if constexpr (table_model && FourSamples::available) {
      // Segments k..k+3 full and hit-free, sample k due for its brick test (the next three go
      // unchecked anyway): the four at once, the brick tested on lane 0, then composited one by
      // one, so the result is bitwise the one-at-a-time path's.
      if (four && unchecked == 0 && k + 4 < segments && next_hit_t >= (t0 + float(k + 3) * s) + s) {
        const FourSamples four_samples(cells, o, d, t0, s, k);
        if (ess) {
          const SampleCell cell0 = four_samples.first_brick_cell();
          if (ess->empty(cell0)) {
            k = skip_empty_bricks(seg, *ess, cell0, k, double(next_hit_t), counts.skipped);
            continue;
          }
        }
        std::uint32_t index[4];
        four_samples.lookup(sampler, *model.lut, index);
        int l = 0;
        if constexpr (Shaded) {
          for (; l < 4; ++l) {
            const float mid = (t0 + float(k + l) * s) + 0.5f * s;  // as locate4 places lane l
            if (run.add(lit(sampler, p, dir_world, o + mid * d, model.lut->rgba_step[index[l]]), ert)) break;
          }
        } else {
          while (l < 4 && !run.add(model.lut->rgba_step[index[l]], ert)) ++l;
        }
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
    const float seg_start = t0 + float(k) * s;
    if (!(next_hit_t >= seg_start + s)) break;  // a hit in this segment (or a NaN t)
    const float mid = seg_start + 0.5f * s;
    const SampleCell cell = cells.locate(o + mid * d);
    if (ess) {
      if (unchecked > 0) {
        --unchecked;
      } else if (ess->empty(cell)) {
        k = skip_empty_bricks(seg, *ess, cell, k, double(next_hit_t), counts.skipped);
        continue;
      } else {
        unchecked = kUncheckedAfterOccupied;
      }
    }
    ++classified;
    glm::vec4 c = model.classify(cell);
    if constexpr (Shaded) c = lit(sampler, p, dir_world, o + mid * d, c);
    if (run.add(c, ert)) {
      stopped = true;
      break;
    }
  }
  acc = run.result();
  counts.samples += classified;
  return {k, stopped};
}

// Segment k in general: possibly the short last one, possibly shaded, possibly split by
// surface hits (each part with the corrected opacity, or the naive merge without correction).
// Returns the last segment consumed (more than k after an empty-space skip) and whether the ray
// terminated.
template <class Model>
[[gnu::always_inline]] inline StepEnd composite_segment(const Model& model, const Segments& seg,
                                                        const CompositeParams& p, const VolumeSpan& span, int k,
                                                        HitCursor& hits, RayAccumulator& acc, MarchCounts& counts) {
  const auto& sampler = *model.sampler;
  const float s = seg.s;
  const float seg_start = seg.start(k);
  // Only the last segment is short; deciding by index keeps rounding in seg_start + s from
  // making every segment "partial" (and paying a pow for it).
  const bool last_segment = k + 1 == seg.count;
  const float seg_end = last_segment ? seg.t1 : seg_start + s;
  const float len = last_segment ? seg.t1 - seg_start : s;
  const float mid = seg_start + 0.5f * len;
  const glm::vec3 pos = seg.o + mid * seg.d;
  const SampleCell cell = sampler.cells.locate(pos);
  const bool hit_here = hits.more() && hits.hits[hits.next].t < seg_end;
  glm::vec4 c(0.f);
  if (p.ess && p.ess->empty(cell)) {
    // No hit, no opacity: the accumulator and the termination test are unchanged.
    if (!hit_here) return {skip_empty_bricks(seg, *p.ess, cell, k, double(hits.next_t()), counts.skipped), false};
    ++counts.skipped;
  } else {
    c = model.classify(cell);
    ++counts.samples;
  }
  const glm::vec3 rgb(p.shading ? lit(sampler, p, span.dir_world, pos, c) : c);
  const float inv_s = seg.inv_s;
  if (!hit_here) {
    // No branch on the sample's opacity: it flips at every tissue boundary, so it is
    // mispredicted often, and adding opacity 0 changes neither colour nor alpha (w = 0).
    acc.add(rgb, len < s ? corrected_opacity(c.a, len * inv_s) : c.a);
  } else if (p.opacity_correction) {
    float cur = seg_start;
    while (hits.more() && hits.hits[hits.next].t < seg_end) {
      const SurfaceHit& hit = hits.hits[hits.next++];
      const float part = hit.t - cur;
      if (part > 0.f && c.a > 0.f) acc.add(rgb, corrected_opacity(c.a, part * inv_s));
      composite_surface(hit, p, span.dir_world, acc);
      cur = std::max(cur, hit.t);
    }
    const float rest = seg_end - cur;
    if (rest > 0.f && c.a > 0.f) acc.add(rgb, corrected_opacity(c.a, rest * inv_s));
  } else {
    while (hits.more() && hits.hits[hits.next].t < mid) composite_surface(hits.hits[hits.next++], p, span.dir_world, acc);
    acc.add(rgb, len < s ? corrected_opacity(c.a, len * inv_s) : c.a);
    while (hits.more() && hits.hits[hits.next].t < seg_end) composite_surface(hits.hits[hits.next++], p, span.dir_world, acc);
  }
  return {k, terminates(acc, p)};
}

}  // namespace compositing

// One ray: the surfaces before the volume, the march through it (hit-free runs and general
// segments, empty bricks skipped), the surfaces after it; early termination anywhere.
template <class Model>
RayAccumulator composite_volume(const Model* model, const VolumeSpan& span, const HitList& hit_list,
                                const CompositeParams& p, CompositeCounters& counters) {
  using namespace compositing;
  RayAccumulator acc;
  HitCursor hits{hit_list.hits, hit_list.count};
  if (model && span.t1 > span.t0) {
    if (composite_surfaces_before(span.t0, hits, p, span.dir_world, acc)) {
      ++counters.rays_terminated_early;  // the volume was left
      return acc;
    }
    const Segments seg(span, p.step_mm);
    MarchCounts counts;
    for (int k = 0; k < seg.count; ++k) {
      if (!p.reference_path) {
        const StepEnd run =
            p.shading ? composite_hit_free_run<true>(*model, seg, p, span.dir_world, hits.next_t(), k, acc, counts)
                      : composite_hit_free_run<false>(*model, seg, p, span.dir_world, hits.next_t(), k, acc, counts);
        k = run.last;
        if (run.terminated) {
          terminates(acc, p);  // closes the ray (mean fill)
          counts.flush(counters);
          ++counters.rays_terminated_early;  // the run ends before the last segment: samples were left
          return acc;
        }
        if (k == seg.count) break;  // an empty-space skip reached the end of the span
      }
      const StepEnd step = composite_segment(*model, seg, p, span, k, hits, acc, counts);
      k = step.last;
      if (step.terminated) {
        counts.flush(counters);
        if (k + 1 < seg.count || hits.more()) ++counters.rays_terminated_early;
        return acc;
      }
    }
    counts.flush(counters);
  }
  if (composite_surfaces_before(std::numeric_limits<float>::infinity(), hits, p, span.dir_world, acc) &&
      hits.more())
    ++counters.rays_terminated_early;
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
