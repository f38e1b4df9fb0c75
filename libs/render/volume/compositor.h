#pragma once
// Merges one ray's volume samples and surface hits by t and accumulates front to back.
//
// The volume between entry t0 and exit t1 is cut into segments of the sample step s; each
// segment is classified once, at its midpoint. A surface hit inside a segment splits it: each
// part of length l gets the corrected opacity O' = 1 - (1 - O)^(l / s), so a homogeneous medium
// composites to the same total whatever surfaces lie inside it. Without correction the sample is
// composited whole at its midpoint, before or after the hit (the naive merge, kept to measure).
//
// Pre-integrated classification (CompositeParams::preintegrated, see preintegration.h) takes the
// samples at the segments' ends instead and classifies each segment from its pair: a surface hit
// splits the segment at the value interpolated between the ends, each part pre-integrated over
// its own length (so the parts keep exactly the whole segment's opacity).
//
// The segments' phase: with VolumeSpan::phase > 0 (per-pixel jitter) the grid of segment
// boundaries starts phase * s before the entry, so the first segment is shorter; a fixed phase
// for all pixels turns every iso-surface into the contour rings of the sampling shells.
//
// Empty-space skipping passes over samples in bricks the classification makes transparent
// (they would add exactly nothing), jumping to the brick's exit when no surface lies between.
// Early termination stops once the accumulated opacity reaches the threshold: what is left
// could change the pixel by at most 1 - threshold per channel. The stopped ray is closed with
// its mean colour (colour / alpha, alpha 1), an estimate of what lies behind whose error has
// the same bound and is much smaller behind homogeneous tissue (ert_mean_fill).
//
// Beam highlighting: a sample inside a radiotherapy beam takes on the beam's tint. Inside is
// known from the ray's hits on the beams' closed surfaces (BeamInside), so it changes only at
// hits: the hit-free runs between them are tinted as a whole, and a sample split by a beam's
// boundary is split like at any surface, its parts with the corrected opacity and the tint of
// their side. No point-in-beam test per sample.
#include <algorithm>
#include <bit>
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
#include "render/volume/preintegration.h"
#include "render/volume/shading.h"
#include "render/volume/volume_sampler.h"

namespace rvx {

struct CompositeCounters {
  std::uint64_t samples = 0;
  std::uint64_t samples_skipped = 0;
  std::uint64_t rays_terminated_early = 0;
};

// A highlighted beam's tint: samples inside move `strength` of the way to `rgb`.
struct BeamTint {
  glm::vec3 rgb{0.f, 1.f, 0.f};
  float strength = 0.f;
};
// Beams a ray tracks for highlighting (the first ones with highlighting on; others keep their
// surface but tint nothing).
inline constexpr int kMaxHighlightedBeams = 64;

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
  // Segments classified from their two end samples (the models' `pre` tables) instead of their
  // midpoint.
  bool preintegrated = false;
  // Adaptive (tables only, needs TableModel::pre): point samples, and where two neighbouring
  // samples lie on different linear pieces of the table, the stretch between them pre-integrated
  // (composite_adaptive_run).
  bool adaptive = false;
  const EmptySpaceView* adaptive_bricks = nullptr;  // the bricks, with or without skipping
  // Every segment through composite_segment, one sample at a time: the reference the fast runs
  // (four lanes, registers, shading inside the run) are tested against bit for bit.
  bool reference_path = false;
  // Beam highlighting (null when no beam is highlighted): per mesh the slot of the highlighted
  // beam whose surface it is (-1: none) and per slot its tint; face_normal is then set too (its
  // sign says whether a hit enters or leaves the outward-oriented beam surface).
  const std::int8_t* beam_slot_of_mesh = nullptr;
  const BeamTint* beam_tint = nullptr;
};

// The volume part of a ray in index space: p(t) = origin_idx + t * dir_idx for t in [t0, t1].
struct VolumeSpan {
  glm::vec3 origin_idx;
  glm::vec3 dir_idx;
  float t0 = 0.f, t1 = -1.f;  // empty when t1 <= t0
  glm::vec3 dir_world{0.f, 1.f, 0.f};  // the ray's direction, for shading
  // In [0, 1): the segment grid starts phase * step before t0 (0: at t0, every pixel alike).
  float phase = 0.f;
  // Every sample before empty_before lies in an empty brick (the pixel's OccupiedDepth; -inf: not
  // known): the march of composite_interleaved_rays passes over those segments at once, as the
  // brick skips would one cube at a time.
  float empty_before = -std::numeric_limits<float>::infinity();
};

// The per-pixel phase of the sampling start (RenderSettings::jitter): interleaved gradient noise
// (Jimenez 2014), a function of the pixel alone, so images are bitwise the same whatever the
// thread count or tile order, and neighbouring pixels get well-spread phases (the rings of a
// fixed phase become fine noise, not a coarser pattern).
inline float sampling_phase(int x, int y) {
  const double f = 0.06711056 * double(x) + 0.00583715 * double(y);
  const double g = 52.9829189 * (f - std::floor(f));
  const float phase = float(g - std::floor(g));
  return phase < 1.f ? phase : 0.f;
}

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
  const PreIntegrationTable* pre = nullptr;  // with CompositeParams::preintegrated
  glm::vec4 classify(const SampleCell& c) const { return lut->lookup(sampler->interpolate(c)); }

  // Pre-integrated: a segment end, and a segment between two of them.
  struct End {
    float value;
    TablePoint point;
  };
  End end(const SampleCell& c) const {
    const float v = sampler->interpolate(c);
    return {v, pre->locate(v)};
  }
  // The end at fraction f of the way from a to b (a surface hit inside a segment).
  End between(const End& a, const End& b, float f) const {
    const float v = a.value + (b.value - a.value) * f;
    return {v, pre->locate(v)};
  }
  template <class Mid>
  glm::vec4 segment(const End& front, const End& back, float length_mm, float /*step_fraction*/, Mid&&) const {
    return pre->segment(front.point, back.point, length_mm);
  }
};

template <class Voxel>
struct LabelModel {
  using voxel_type = Voxel;
  const VolumeSampler<Voxel>* sampler;
  LabelLookup labels;
  const LabelPreIntegration* pre = nullptr;  // with CompositeParams::preintegrated
  glm::vec4 classify(const SampleCell& c) const {
    return labels.classify(sampler->cells, c, sampler->interpolate(c));
  }

  // Pre-integrated: a segment end is its intensity and, where the 8 voxels around it carry one
  // label, that label. A segment with the same single label at both ends is pre-integrated with
  // that label's table; one that touches a label boundary is classified at its midpoint (the
  // mask-weighted blend of label_classifier.h, opacity corrected for its length).
  static constexpr std::uint32_t kMixed = 0xffffffffu;
  struct End {
    float value;
    std::uint32_t label;  // kMixed at a boundary
  };
  End end(const SampleCell& c) const {
    const CellLocator& g = sampler->cells;
    const Label* b = labels.labels + c.base;
    const Label l0 = b[0];
    const bool one = l0 == b[g.di] && l0 == b[g.dj] && l0 == b[g.dj + g.di] && l0 == b[g.dk] &&
                     l0 == b[g.dk + g.di] && l0 == b[g.dk + g.dj] && l0 == b[g.dk + g.dj + g.di];
    return {sampler->interpolate(c), one ? std::uint32_t(l0) : kMixed};
  }
  End between(const End& a, const End& b, float f) const {
    return {a.value + (b.value - a.value) * f, a.label == b.label ? a.label : kMixed};
  }
  // mid(): the midpoint's cell and intensity, computed only for boundary segments.
  template <class Mid>
  glm::vec4 segment(const End& front, const End& back, float length_mm, float step_fraction, Mid&& mid) const {
    if (front.label == back.label && front.label != kMixed)
      return pre->segment(Label(front.label), front.value, back.value, length_mm);
    const auto [cell, value] = mid();
    glm::vec4 c = labels.classify(sampler->cells, cell, value);
    c.a = 1.f - std::pow(1.f - c.a, step_fraction);
    return c;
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
  float t0, t1;    // the segment grid's origin (the entry less phase * s) and the span's exit
  float entry;     // the span's entry, where the first segment starts
  float s, inv_s;  // the step and its inverse
  int count;       // ceil((t1 - t0) / s); only the first (with a phase) and last can be shorter
  bool first_partial;  // the first segment starts after t0 (phase > 0)
  double inv_s_d;      // 1 / s in double, for the brick exits
  BrickExits exits;    // set when there is empty-space skipping
  RayLanes lanes;      // o, d, t0, s in four lanes, for the four-sample steps

  Segments() = default;
  Segments(const VolumeSpan& span, float step, const EmptySpaceView* ess)
      : o(span.origin_idx), d(span.dir_idx), t0(span.t0 - span.phase * step), t1(span.t1), entry(span.t0), s(step),
        inv_s(1.f / step), count(int(std::ceil((span.t1 - t0) * inv_s))), first_partial(t0 < entry),
        inv_s_d(1.0 / double(step)), lanes(o, d, t0, s) {
    if (ess) {
      const glm::dvec3 o_idx(span.origin_idx), d_idx(span.dir_idx);
      exits = ess->exits(o_idx, d_idx, 1.0 / d_idx);
    }
  }

  // count for the span and step, without the rest.
  static int count_of(const VolumeSpan& span, float step) {
    const float t0 = span.t0 - span.phase * step;
    return int(std::ceil((span.t1 - t0) * (1.f / step)));
  }

  float start(int k) const { return t0 + float(k) * s; }
  // Where segment k begins and where segment k - 1 ends: the grid clipped to the span.
  float boundary(int k) const { return k == 0 ? entry : (k >= count ? t1 : start(k)); }
};

// The highlighted beams a ray is inside and their mixed tint. Each hit on a beam's closed,
// outward-oriented surface enters (n . d < 0) or leaves it: the count of pieces entered minus
// left is positive inside, which is entry/exit parity for one piece and the union for
// overlapping pieces (an arc's control points). A second crossing in the same sense at the same
// t is the same crossing found on both faces of an edge (a non-watertight test) and counts once;
// a leaving crossing with nothing entered (an entry lost on an edge) leaves the count at 0.
// Overlapping beams mix: strength 1 - prod(1 - s_i), colour the strength-weighted mean.
struct BeamInside {
  std::uint64_t inside = 0;   // slots with a positive count
  std::uint64_t touched = 0;  // slots whose count and last crossing below are set
  std::uint64_t last_entered = 0;
  std::uint32_t changes = 0;  // bumped whenever the tint changes
  BeamTint tint{glm::vec3(0.f), 0.f};
  std::int16_t count[kMaxHighlightedBeams];
  float last_t[kMaxHighlightedBeams];

  [[gnu::always_inline]] glm::vec4 apply(const glm::vec4& c) const {
    return glm::vec4(glm::vec3(c) + tint.strength * (tint.rgb - glm::vec3(c)), c.a);
  }

  [[gnu::noinline]] void cross(int slot, float t, bool entering, const BeamTint* tints) {
    const std::uint64_t bit = std::uint64_t(1) << slot;
    if (!(touched & bit)) {
      touched |= bit;
      count[slot] = 0;
      last_t[slot] = -std::numeric_limits<float>::infinity();
    } else if (bool(last_entered & bit) == entering &&
               std::abs(t - last_t[slot]) <= 1e-5f * std::max(1.f, std::abs(t))) {
      return;
    }
    last_t[slot] = t;
    last_entered = entering ? last_entered | bit : last_entered & ~bit;
    if (entering) ++count[slot];
    else if (count[slot] > 0) --count[slot];
    const std::uint64_t now = count[slot] > 0 ? inside | bit : inside & ~bit;
    if (now == inside) return;
    inside = now;
    ++changes;
    glm::vec3 weighted(0.f);
    float sum = 0.f, clear = 1.f;
    for (std::uint64_t m = inside; m; m &= m - 1) {
      const BeamTint& b = tints[std::countr_zero(m)];
      weighted += b.strength * b.rgb;
      sum += b.strength;
      clear *= 1.f - b.strength;
    }
    tint = sum > 0.f ? BeamTint{weighted / sum, 1.f - clear} : BeamTint{glm::vec3(0.f), 0.f};
  }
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

// One surface hit: the face's mesh colour and opacity, shaded by the face normal when shading;
// a highlighted beam's face also moves the ray into or out of that beam.
// Out of line: it has several callers on the rarer paths, and inlined copies grow the general
// segment step around the gradient's calls (more registers to save there).
[[gnu::noinline]] inline void composite_surface(const SurfaceHit& hit, const CompositeParams& p, const glm::vec3& dir_world,
                              RayAccumulator& acc, BeamInside& beams) {
  const std::uint32_t mesh = p.mesh_of_face[hit.face];
  if (p.beam_slot_of_mesh) {
    const int slot = p.beam_slot_of_mesh[mesh];
    if (slot >= 0) beams.cross(slot, hit.t, glm::dot(p.face_normal[hit.face], dir_world) < 0.f, p.beam_tint);
  }
  const glm::vec4& c = p.mesh_rgba[mesh];
  if (p.shading && p.face_normal)
    acc.add(p.phong.shade(glm::vec3(c), glm::dot(p.face_normal[hit.face], dir_world)), c.a);
  else
    acc.add(glm::vec3(c), c.a);
}

// The surface hits before `t` (all that are left for t = +infinity); true when the ray
// terminated.
[[gnu::always_inline]] inline bool composite_surfaces_before(float t, HitCursor& hits, const CompositeParams& p,
                                      const glm::vec3& dir_world, RayAccumulator& acc, BeamInside& beams) {
  while (hits.more() && hits.hits[hits.next].t < t) {
    composite_surface(hits.hits[hits.next++], p, dir_world, acc, beams);
    if (terminates(acc, p)) return true;
  }
  return false;
}

// Empty-space skip from segment k, whose sample lies in an empty brick (`cell`, at distance
// `dist`): the last segment that is certainly empty too, as far as the bricks and the next hit
// allow. Segment m is skipped when its midpoint t0 + (m + 0.5) s lies before the exit of the
// empty cube around the brick, or of the empty box ahead of it by the ray's octant (itself pulled in by 0.01 voxel, which covers the float rounding
// of sample positions) less kExitSlack segments (covering the rounding of the segment index
// here), and when it ends one segment before the next hit (the slack there keeps a hit out of
// a skipped segment whatever the float rounding of the segment ends: a hit's segment must be
// composited as without skipping):
//   last = min(floor(x_exit - slack), floor(x_hit) - 1, segments - 1),
// one truncation where x >= 0 (without SSE4.1 each std::floor is a branchy sequence, and this
// runs at every brick visit); x < 0 means no jump either way. Counts k..last as skipped.
// The first sample after the jump then (nearly always) lies beyond the cube's exit, in a brick
// not yet seen (a whole segment of slack on the exit side left it inside the cube, and the ray
// looked up the brick by the exit once more for nothing; docs/measurements.md).
inline constexpr double kExitSlack = 1.0 / 16.0;
[[gnu::always_inline]] inline int skip_empty_bricks(const Segments& seg, const SampleCell& cell, std::uint8_t dist,
                                                    int k, double next_hit_t, std::uint64_t& skipped) {
  ++skipped;
  const double exit = EmptySpaceView::exit_t(cell, dist, seg.exits);
  const double x_exit = (exit - seg.t0) * seg.inv_s_d - (0.5 + kExitSlack);
  const double x_hit = (next_hit_t - seg.t0) * seg.inv_s_d - 2.0;
  const double x = std::min({x_exit, x_hit, double(seg.count - 1)});
  if (!(x >= 0.0)) return k;
  const int last = int(x);
  if (last <= k) return k;
  skipped += std::uint64_t(last - k);
  return last;
}

// The ray's segments before the span's empty_before (the pixel's OccupiedDepth), passed over and
// counted as skipped (as far as the next hit allows, as skip_empty_bricks): the segment the march
// starts at. Segment m is passed over when its midpoint t0 + (m + 0.5) s lies before
// empty_before (less kExitSlack segments), so its sample lies in an empty brick; a
// phase-shortened first segment, whose midpoint lies between those of full segments 0 and 1,
// only with segment 1. The brick skips from there reach the same first occupied sample in the
// same state (nothing classified before it, no unchecked samples), so the march after it is the
// same. (A bound at the far end, where the last occupied brick can lie, gained nothing: the
// octant distances leave the tissue for the volume's exit in one or two skips; docs/measurements.md.)
[[gnu::always_inline]] inline int pass_empty_front(const Segments& seg, const VolumeSpan& span, double next_hit_t,
                                                   std::uint64_t& skipped) {
  const double x_front = (double(span.empty_before) - double(seg.t0)) * seg.inv_s_d - (0.5 + kExitSlack);
  const double x_hit = (next_hit_t - double(seg.t0)) * seg.inv_s_d - 2.0;
  const double x = std::min({x_front, x_hit, double(seg.count - 1)});
  if (!(x >= (seg.first_partial ? 1.0 : 0.0))) return 0;
  const int last = int(x);
  skipped += std::uint64_t(last) + 1;
  return last + 1;
}

// The voxels of the four samples located in `next` (the ray's next group) asked of memory ahead
// of their use (the samples of lanes 0 and 3: the rows either side in the slices either side),
// while the ray goes on with this group. A ray inside tissue takes groups of four one after
// another, each waiting on its voxels' cache lines (a 512x512x300 CT is far larger than the
// caches): the next group's lines then come in while this one and the other interleaved rays'
// steps run. A hint only (no load, no fault): the image is the same.
// The next group (8 ahead was no faster, docs/measurements.md; prefetching where a skip lands
// was slower: most landings find another empty brick). The group located here is the one the
// ray's next step takes (HitFreeRun::Ray::ahead), so the prefetch costs no second location.
inline constexpr int kPrefetchAhead = 4;
template <class Voxel>
[[gnu::always_inline]] inline void four_samples_prefetch(const VolumeSampler<Voxel>& sampler, const Cells4& next) {
#if defined(__SSE2__)
  const CellLocator& c = sampler.cells;
  for (int l = 0; l < 4; l += 3) {
    const Voxel* b = sampler.data + next.base[l];
    __builtin_prefetch(b);
    __builtin_prefetch(b + c.dj);
    __builtin_prefetch(b + c.dk);
    __builtin_prefetch(b + c.dk + c.dj);
  }
#endif
}

// Where a march step ended: the last segment it consumed, and whether the ray terminated there.
struct StepEnd {
  int last;
  bool terminated;
};

// A classified sample's colour lit by the gradient at `pos` (p.shading), exactly as
// composite_segment lights it; transparent samples are not lit (they add nothing).
// lit_by: the same for a gradient already taken (index space).
[[gnu::always_inline]] inline glm::vec4 lit_by(const CompositeParams& p, const glm::vec3& dir_world,
                                               const glm::vec3& gradient, glm::vec4 c) {
  return lit_by_gradient(p.phong, p.gradient_to_world, dir_world, gradient, c);
}
template <class Sampler>
[[gnu::always_inline]] inline glm::vec4 lit(const Sampler& sampler, const CompositeParams& p, const glm::vec3& dir_world,
                                            const glm::vec3& pos, glm::vec4 c) {
  if (c.a > 0.f) c = lit_by(p, dir_world, sampler.gradient(pos), c);
  return c;
}

// The common case from segment k: full-length segments holding no surface hit, composited in
// registers (RunAccumulator), four at a time where FourSamples applies, lit inside the run when
// Shaded. It computes exactly what composite_segment does for them, without that step's tests
// for hits and partial length. Stops before the last segment or one holding a hit (`next_hit_t`),
// or when the ray terminates (`last`: the segment that terminated it). Tinted: every sample
// inside the beams of `tint` (constant between hits).
// Resumable: step() takes one brick skip, one sample or four, so that several rays' runs can be
// taken in turns (composite_interleaved_rays) and their serial chains of brick visits and voxel
// loads overlap; composite_hit_free_run takes the steps of one ray in a row.
template <bool Shaded, bool Tinted, class Model>
struct HitFreeRun {
  // The frame's constants (one HitFreeRun serves every ray of composite_interleaved_rays).
  const Model& model;
  const CompositeParams& p;
  const BeamInside& beams;
  const CellLocator& cells;
  const EmptySpaceView* const ess;
  const float ert;
  static constexpr bool table_model = std::is_same_v<Model, TableModel<typename Model::voxel_type>>;
  const bool four;
  // Shaded: the lighting's constants in lanes, for the four-sample steps.
  struct NoLanes {
    NoLanes(const PhongParams&, const glm::mat3&) {}
  };
  const std::conditional_t<Shaded, PhongLanes, NoLanes> phong4;
  const CellLanes cell_lanes;  // the cells' constants in lanes, for the four-sample steps
  // and the table's (table models only: a label model has none)
  struct NoTableLanes {
    template <class M>
    explicit NoTableLanes(const M&) {}
  };
  static const auto& table_of(const Model& m) {
    if constexpr (table_model) return *m.lut;
    else return m;
  }
  const std::conditional_t<table_model, ClassificationLut::Lanes, NoTableLanes> lut_lanes;
  // The table's entries (table models; null otherwise), read by byte offset in the four-sample
  // steps: one load of the frame's constants instead of three dependent ones per group.
  static const glm::vec4* rgba_of(const Model& m) {
    if constexpr (table_model) return m.lut->rgba_step.data();
    else return nullptr;
  }
  const glm::vec4* const rgba;

  // One ray's run.
  struct Ray {
    int k;
    RunAccumulator run;
    std::uint64_t classified = 0;
    bool stopped = false;
    // After a sample in an occupied brick the next kUncheckedAfterOccupied samples are classified
    // without looking at the bricks: a sample in an empty brick has opacity 0 and adds exactly
    // nothing, so only the skipping is delayed (by at most that many samples where the ray leaves
    // the tissue), while most samples save the brick lookup.
    int unchecked = 0;
    // The next group of four, located by this one for its prefetch (Shaded: with its positions).
    FourSamplesAhead<Shaded> ahead;
    Ray() : k(0), run(RayAccumulator{}) {}
    Ray(int k_, const RayAccumulator& acc) : k(k_), run(acc) {}
    // The run's result into the ray's accumulator and counts.
    [[gnu::always_inline]] StepEnd finish(RayAccumulator& acc, MarchCounts& counts) const {
      acc = run.result();
      counts.samples += classified;
      return {k, stopped};
    }
  };

  [[gnu::always_inline]] HitFreeRun(const Model& model_, const CompositeParams& p_, const BeamInside& beams_)
      : model(model_), p(p_), beams(beams_), cells(model_.sampler->cells), ess(p_.ess), ert(p_.ert_threshold),
        four(table_model && FourSamples::available && FourSamples::takes(*model_.sampler)),
        phong4(p_.phong, p_.gradient_to_world), cell_lanes(model_.sampler->cells), lut_lanes(table_of(model_)),
        rgba(rgba_of(model_)) {}

  // Sample k's brick (lane 0's cell) empty: the skip from it (r.k after it); true then.
  [[gnu::always_inline]] bool skips_bricks(const Segments& seg, const SampleCell& cell0, float next_hit_t,
                                           MarchCounts& counts, Ray& r) const {
    if (!ess) return false;
    const std::uint8_t dist = ess->distance_of(cell0, seg.exits);
    if (!dist) return false;
    r.k = skip_empty_bricks(seg, cell0, dist, r.k, double(next_hit_t), counts.skipped) + 1;
    return true;
  }

  // Segments k..k+3 full and hit-free: the four-sample step may take them.
  [[gnu::always_inline]] static bool four_fit(const Segments& seg, float next_hit_t, int k) {
    return k + 4 < seg.count && next_hit_t >= (seg.t0 + float(k + 3) * seg.s) + seg.s;
  }

  // The four samples from segment r.k, located: the next group located (and kept in r.ahead)
  // for its prefetch, these classified and composited; false when the ray terminated in them.
  // The next group is located only where the next step takes it (four_fit), so that step need
  // not test again.
  [[gnu::always_inline]] bool four_step(const Segments& seg, const glm::vec3& dir_world, float next_hit_t,
                                        const FourSamples& four_samples, Ray& r) const {
    const auto& sampler = *model.sampler;
    const int k = r.k;
    if (four_fit(seg, next_hit_t, k + kPrefetchAhead)) {
      static_assert(kPrefetchAhead == 4, "the group located ahead is the next step's");
      FourSamples next(cell_lanes, seg.lanes, k + kPrefetchAhead);
      next.at(cell_lanes);
      four_samples_prefetch(sampler, next.cells);
      next.keep(r.ahead, k + kPrefetchAhead);
    }
    std::uint32_t offset[4];
    four_samples.table_offsets(sampler, lut_lanes, offset);
    auto entry = [&](int j) __attribute__((always_inline)) -> const glm::vec4& {
      return *reinterpret_cast<const glm::vec4*>(reinterpret_cast<const char*>(rgba) + offset[j]);
    };
    // The four added in turn and tested once (RunAccumulator::accumulate); where the ray
    // terminates inside the group, again one by one up to the sample that terminated it.
    auto add_group = [&](const auto& colour) __attribute__((always_inline)) {
      RunAccumulator run = r.run;
      run.accumulate(colour(0));
      run.accumulate(colour(1));
      run.accumulate(colour(2));
      run.accumulate(colour(3));
      if (!run.reached(ert)) {
        r.run = run;
        return 4;
      }
      int l = 0;
      while (l < 4 && !r.run.add(colour(l), ert)) ++l;
      return l;
    };
    int l;
    if constexpr (Shaded) {
      glm::vec4 c[4];
      int lit = 0;
      for (int j = 0; j < 4; ++j) {
        c[j] = entry(j);
        if constexpr (Tinted) c[j] = beams.apply(c[j]);
        lit += c[j].a > 0.f ? 1 : 0;
      }
      // Any lit: the four gradients and the lighting in four lanes (gradients4, PhongLanes:
      // the scalar bits in each; transparent lanes stay unlit). One lit sample of four
      // already costs about what its gradient alone costs one at a time.
      if (lit > 0) four_samples.light(sampler, phong4, dir_world, c);
      l = add_group([&](int j) __attribute__((always_inline)) -> const glm::vec4& { return c[j]; });
    } else if constexpr (Tinted) {
      l = add_group([&](int j) __attribute__((always_inline)) { return beams.apply(entry(j)); });
    } else {
      l = add_group(entry);
    }
    r.classified += std::uint64_t(std::min(l + 1, 4));
    if (l < 4) {
      r.k = k + l;
      r.stopped = true;
      return false;
    }
    r.k = k + 4;
    return true;
  }

  // One step of ray r's run; false once it has ended (r.k, r.stopped: where and how).
  [[gnu::always_inline]] bool step(const Segments& seg, const glm::vec3& dir_world, float next_hit_t,
                                   MarchCounts& counts, Ray& r) const {
    int k = r.k;
    if constexpr (table_model && FourSamples::available) {
      // Segments k..k+3 full and hit-free, sample k due for its brick test (the next three go
      // unchecked anyway): the four at once, the brick tested on lane 0, then composited one by
      // one, so the result is bitwise the one-at-a-time path's.
      // Lane 0's brick (its cell is the scalar locate's) tested before the cells' offsets: most
      // brick tests find an empty brick where a ray crosses air or transparent tissue, and then
      // the four samples are never needed. The group located by the four-sample step before (for
      // its prefetch, only where four_fit holds: that step left unchecked at 0) has its cells
      // already, and every test below is known to pass for it.
      if (r.ahead.k == k) {
        if (skips_bricks(seg, r.ahead.lane0(), next_hit_t, counts, r)) return true;
        FourSamples four_samples(r.ahead);
        return four_step(seg, dir_world, next_hit_t, four_samples, r);
      }
    }
    const int segments = seg.count;
    if (!(k + 1 < segments)) return false;
    const auto& sampler = *model.sampler;
    if constexpr (table_model && FourSamples::available) {
      if (four && r.unchecked == 0 && four_fit(seg, next_hit_t, k)) {
        FourSamples four_samples(cell_lanes, seg.lanes, k);
        if (skips_bricks(seg, four_samples.lane0(), next_hit_t, counts, r)) return true;
        four_samples.at(cell_lanes);
        return four_step(seg, dir_world, next_hit_t, four_samples, r);
      }
    }
    const glm::vec3 o = seg.o, d = seg.d;
    const float t0 = seg.t0, s = seg.s;
    const float seg_start = t0 + float(k) * s;
    if (!(next_hit_t >= seg_start + s)) return false;  // a hit in this segment (or a NaN t)
    const float mid = seg_start + 0.5f * s;
    const SampleCell cell = cells.locate(o + mid * d);
    if (ess) {
      if (r.unchecked > 0) {
        --r.unchecked;
      } else if (const std::uint8_t dist = ess->distance_of(cell, seg.exits)) {
        r.k = skip_empty_bricks(seg, cell, dist, k, double(next_hit_t), counts.skipped) + 1;
        return true;
      } else {
        r.unchecked = kUncheckedAfterOccupied;
      }
    }
    ++r.classified;
    glm::vec4 c = model.classify(cell);
    if constexpr (Tinted) c = beams.apply(c);
    if constexpr (Shaded) c = lit(sampler, p, dir_world, o + mid * d, c);
    if (r.run.add(c, ert)) {
      r.stopped = true;
      return false;
    }
    r.k = k + 1;
    return true;
  }
};

template <bool Shaded, bool Tinted, class Model>
[[gnu::always_inline]] inline StepEnd composite_hit_free_run(const Model& model, const Segments& seg,
                                                             const CompositeParams& p, const glm::vec3& dir_world,
                                                             float next_hit_t, int k, RayAccumulator& acc,
                                                             MarchCounts& counts, const BeamInside& beams) {
  const HitFreeRun<Shaded, Tinted, Model> run(model, p, beams);
  typename HitFreeRun<Shaded, Tinted, Model>::Ray r(k, acc);
  while (run.step(seg, dir_world, next_hit_t, counts, r)) {
  }
  return r.finish(acc, counts);
}

// How the stretch between two neighbouring samples of adaptive classification is refined: point
// sub-samples at 1/kAdaptiveSubSamples of the step, twice as many where the stretch crosses more
// than one control point of the table (a band crossed whole). Measured on the demo
// (docs/classification.md): as accurate as pre-integrating the stretch in four refined pieces
// (1 voxel: 0.464 % against 0.480 % RMSE; 1/2 voxel: 0.179 % both) at a quarter of its
// instructions, and 4 rather than 2 sub-samples where one control point is crossed (0.464 %
// against 0.516 %).
inline constexpr int kAdaptiveSubSamples = 4;

// The pending sample's part and the refined stretch to its right neighbour, for two samples on
// different pieces of the table. pair.a < 0: no stretch after all (a NaN or infinite value in
// the pair; or both samples in empty bricks, whose stretch adds nothing with or without
// skipping).
struct AdaptiveParts {
  glm::vec4 sample;  // opacity 0: nothing to add
  glm::vec4 pair;
};
[[gnu::always_inline]] inline glm::vec4 adaptive_half(const glm::vec4& c) {
  return glm::vec4(glm::vec3(c), 1.f - std::sqrt(1.f - c.a));
}
// The frame's constants the refined stretches read, in lanes (built once per run).
struct AdaptiveLanes {
  CellLanes cells;
  ClassificationLut::Lanes lut;
  explicit AdaptiveLanes(const CellLocator& c, const ClassificationLut& t) : cells(c), lut(t) {}
};
// The right sample's value v and piece q; the pending sample's value pv, piece pq, colour pc.
template <bool Shaded, bool Tinted, class Voxel>
[[gnu::noinline]] AdaptiveParts adaptive_parts(const VolumeSampler<Voxel>& sampler, const ClassificationLut& lut,
                                               const AdaptiveLanes& lanes, const CompositeParams& p,
                                               const glm::vec3& dir_world, const glm::vec3& mid_k,
                                               const glm::vec3& step_dir, float s, float pv, float v, int q, int pq,
                                               bool both_clear, bool left_taken, const glm::vec4& pc,
                                               const BeamInside& beams) {
  static_assert(kAdaptiveSubSamples == 4, "the sub-samples come in the four lanes of sample4_along");
  const CellLocator& cells = sampler.cells;
  bool bend = std::isfinite(v - pv);
  // Samples in empty bricks are transparent, so only a transparent pair (`both_clear`) needs the
  // bricks looked up.
  if (bend && both_clear && p.adaptive_bricks && p.adaptive_bricks->distance_of(cells.locate(mid_k)) &&
      p.adaptive_bricks->distance_of(cells.locate(mid_k + s * step_dir)))
    bend = false;
  AdaptiveParts parts{glm::vec4(0.f), glm::vec4(0.f, 0.f, 0.f, -1.f)};
  if (!bend) {
    if (left_taken) parts.sample = adaptive_half(pc);  // its right half
    else parts.sample = pc;
    return parts;
  }
  if (!left_taken) parts.sample = adaptive_half(pc);
  const bool eighth = std::abs(q - pq) > 1;
  // s / n for n = 4 or 8 (a power of two: the same bits as the division), chosen without a branch.
  const float l = s * (eighth ? 0.125f : 0.25f);
  const float* const sub_t = eighth ? lut.sub_t8.data() : lut.sub_t4.data();
  // The sub-samples at mid_k + (j + 1/2) l d, composited front to back into one colour: the first
  // four, and the next four where there are eight (one branch, not a loop's two).
  glm::vec3 rgb(0.f);
  float transmittance = 1.f;
  auto four = [&](int first) __attribute__((always_inline)) {
    float value[4];
    std::uint32_t index[4];
    sampler.sample4_along(lanes.cells, mid_k, step_dir, first, l, value);
    lut.index4(lanes.lut, value, index);
    lut.composite_sub4(index, sub_t, rgb, transmittance);
  };
  four(0);
  if (eighth) four(4);
  const float alpha = 1.f - transmittance;
  glm::vec4 c = alpha > 0.f ? glm::vec4(rgb / alpha, alpha) : glm::vec4(0.f);
  if constexpr (Tinted) c = beams.apply(c);
  if constexpr (Shaded) c = lit(sampler, p, dir_world, mid_k + (0.5f * s) * step_dir, c);
  parts.pair = c;
  return parts;
}

// Adaptive classification of a hit-free run (the table model; otherwise as
// composite_hit_free_run). Each sample k at its segment's midpoint m_k stands for that segment,
// as in the point path, except where it and its right neighbour lie on different pieces of the
// table (ClassificationLut::piece: a control point with opacity on either side, i.e. a band edge
// or a shell's ramp, lies between their values, or their opacities per step differ by about
// kAdaptiveOpacityStep or more). There the stretch [m_k, m_k+1] is sampled finer
// (adaptive_parts: 4 or 8 point sub-samples), and the two samples keep only their outer halves
// (opacity 1 - sqrt(1 - a)). Where the table is linear between neighbours and the opacity
// changes little, the point sample is already second-order accurate (midpoint rule); where it
// bends or the opacity changes fast, a narrow band or a thin shell's ramp between the samples is
// sampled at a fraction of the step.
// A sample is composited once its right neighbour is known (the pending sample). The run's ends
// (a surface hit, the last segment, the span's start) pair with nothing: the point sample there.
// Four samples at a time where FourSamples applies, as the point run takes them; where none of
// the four pairs they close bends (their pieces and the pending sample's all equal, the common
// case), they are composited as the point run composites them, one sample later.
// Empty-space skips: a pair of two samples in empty bricks adds nothing (both transparent, and
// the rule above is applied with or without skipping, CompositeParams::adaptive_bricks), so a
// skip needs the values only of the samples that pair with occupied ones: the image is bitwise
// the one without skipping. `after_skip`: sample k - 1 ended an empty-space skip taken before the
// run (by the general step, from a phase-shortened first segment); it is pending, lazily, as after
// a skip inside the run, so that it pairs with sample k as it does without skipping (without that,
// sample k started the run unpaired: a different image wherever the pair bends, i.e. where a skip
// lands on tissue, which at steps of 2-4 voxels it often does).
template <bool Shaded, bool Tinted, class Voxel>
[[gnu::always_inline]] inline StepEnd composite_adaptive_run(const TableModel<Voxel>& model, const Segments& seg,
                                                             const CompositeParams& p, const glm::vec3& dir_world,
                                                             float next_hit_t, int k, bool after_skip,
                                                             RayAccumulator& acc, MarchCounts& counts,
                                                             const BeamInside& beams) {
  const auto& sampler = *model.sampler;
  const ClassificationLut& lut = *model.lut;
  const std::uint16_t* const piece = lut.piece.data();
  const glm::vec4* const rgba = lut.rgba_step.data();
  const CellLocator cells = sampler.cells;
  const EmptySpaceView* const ess = p.ess;
  const float ert = p.ert_threshold;
  const glm::vec3 o = seg.o, d = seg.d;
  const float t0 = seg.t0, s = seg.s;
  const int segments = seg.count;
  const bool four = FourSamples::available && FourSamples::takes(sampler);
  const AdaptiveLanes lanes(cells, lut);
  RunAccumulator run(acc);
  // Counted in locals (a store through `counts` would make the compiler reload what it may alias).
  std::uint64_t classified = 0, skipped = 0;
  bool stopped = false;
  int unchecked = 0;
  // The pending sample: its segment, value, piece, colour (tinted, lit), and whether its left half
  // went into the stretch before it. `lazy`: the last sample of an empty-space skip, its value
  // not taken yet (needed only if the next sample is classified).
  bool pending = after_skip, left_taken = false, lazy = after_skip;
  int pk = k - 1;
  float pv = 0.f;
  std::uint16_t ppiece = 0;
  glm::vec4 pc(0.f);
  auto mid_of = [&](int j) __attribute__((always_inline)) { return o + ((t0 + float(j) * s) + 0.5f * s) * d; };
  // A sample's colour as the point run composites it.
  auto colour = [&](int j, std::uint32_t i) __attribute__((always_inline)) {
    glm::vec4 c = rgba[i];
    if constexpr (Tinted) c = beams.apply(c);
    if constexpr (Shaded) c = lit(sampler, p, dir_world, mid_of(j), c);
    return c;
  };
  // Composites the pending sample now that its right neighbour (value v, entry i) is known; true
  // when the ray terminated. A pair on two pieces is rare: its parts come from out of line.
  auto settle = [&](float v, std::uint32_t i) __attribute__((always_inline)) {
    if (lazy) {
      lazy = false;
      pv = sampler.interpolate(cells.locate(mid_of(pk)));
      const std::uint32_t pi = std::uint32_t(lut.index(pv));
      ppiece = piece[pi];
      pc = rgba[pi];  // transparent (an empty brick): not tinted or lit
      left_taken = false;
    }
    if (piece[i] == ppiece && !(std::abs(rgba[i].a - pc.a) > kAdaptiveOpacityChange)) [[likely]] {
      if (!left_taken) [[likely]]
        return run.add(pc, ert);
      left_taken = false;
      const glm::vec4 right = adaptive_half(pc);  // its right half: the left went into the stretch
      return right.a > 0.f && run.add(right, ert);
    }
    const bool both_clear = !(pc.a > 0.f) && !(rgba[i].a > 0.f);
    const AdaptiveParts parts = adaptive_parts<Shaded, Tinted>(sampler, lut, lanes, p, dir_world, mid_of(pk), d, s, pv, v,
                                                               piece[i], ppiece, both_clear, left_taken, pc, beams);
    left_taken = parts.pair.a >= 0.f;
    if (parts.sample.a > 0.f && run.add(parts.sample, ert)) return true;
    return left_taken && run.add(parts.pair, ert);
  };
  auto take = [&](int j, float v, std::uint32_t i) __attribute__((always_inline)) {
    pc = colour(j, i);
    pending = true;
    pk = j;
    pv = v;
    ppiece = piece[i];
  };
  // An empty-space skip from sample k (in an empty brick, `cell`): k settles a pending occupied
  // sample, and the last skipped sample becomes pending, lazily. Where that settling terminates
  // the ray, only k is counted (as skipped): the march without skipping stops counting there too.
  // `cell`: sample k's cell; its indices at least (the bricks), located whole here if needed.
  auto skip = [&](const SampleCell& cell, std::uint8_t dist) __attribute__((always_inline)) {
    if (pending && !lazy) {
      const float v = sampler.interpolate(cells.locate(mid_of(k)));
      if (settle(v, std::uint32_t(lut.index(v)))) {
        ++skipped;
        return true;
      }
    }
    const int last = skip_empty_bricks(seg, cell, dist, k, double(next_hit_t), skipped);
    pending = lazy = true;
    pk = last;
    k = last;
    return false;
  };
  for (; k + 1 < segments; ++k) {
    if constexpr (FourSamples::available) {
      if (four && unchecked == 0 && k + 4 < segments && next_hit_t >= (t0 + float(k + 3) * s) + s) {
        // Lane 0's brick tested from the cells' indices, before their offsets (as the point run).
        FourSamples four_samples(lanes.cells, seg.lanes, k);
        if (ess) {
          const SampleCell cell0 = four_samples.lane0();
          if (const std::uint8_t dist = ess->distance_of(cell0, seg.exits)) {
            if (skip(cell0, dist)) {
              k = pk;
              stopped = true;
              break;
            }
            continue;
          }
        }
        four_samples.at(lanes.cells);
        std::uint32_t index[4];
        float value[4];
        four_samples.lookup(sampler, lanes.lut, index, value);
        // Counted as the one-at-a-time path counts them: where the ray terminates, the samples
        // up to the one whose value settled the terminating sample.
        const std::uint32_t q0 = piece[index[0]], q1 = piece[index[1]], q2 = piece[index[2]], q3 = piece[index[3]];
        const float a0 = rgba[index[0]].a, a1 = rgba[index[1]].a, a2 = rgba[index[2]].a, a3 = rgba[index[3]].a;
        // Integer ors, not ||: no branch per pair (and no clang -Wbitwise-instead-of-logical).
        const bool steady = (int(std::abs(a0 - pc.a) > kAdaptiveOpacityChange) | int(std::abs(a1 - a0) > kAdaptiveOpacityChange) |
                             int(std::abs(a2 - a1) > kAdaptiveOpacityChange) | int(std::abs(a3 - a2) > kAdaptiveOpacityChange)) == 0;
        if (pending && !lazy && !left_taken && ((ppiece ^ q0) | (q0 ^ q1) | (q1 ^ q2) | (q2 ^ q3)) == 0 && steady) {
          // No pair bends: the pending sample and k..k+2 whole, k+3 pending.
          if (run.add(pc, ert)) {
            classified += 1;
            k = pk;
            stopped = true;
            break;
          }
          int l = 0;
          while (l < 3 && !run.add(colour(k + l, index[l]), ert)) ++l;
          if (l < 3) {
            classified += std::uint64_t(l + 2);
            k += l;
            stopped = true;
            break;
          }
          classified += 4;
          pc = colour(k + 3, index[3]);
          pk = k + 3;
          pv = value[3];
          ppiece = std::uint16_t(q3);
          k += 3;
          continue;
        }
        int l = 0;
        for (; l < 4; ++l) {
          if (pending && settle(value[l], index[l])) break;
          take(k + l, value[l], index[l]);
        }
        classified += std::uint64_t(std::min(l + 1, 4));
        if (l < 4) {
          k = pk;
          stopped = true;
          break;
        }
        k += 3;
        continue;
      }
    }
    const float seg_start = t0 + float(k) * s;
    if (!(next_hit_t >= seg_start + s)) break;  // a hit in this segment (or a NaN t)
    const SampleCell cell = cells.locate(o + (seg_start + 0.5f * s) * d);
    if (ess) {
      if (unchecked > 0) {
        --unchecked;
      } else if (const std::uint8_t dist = ess->distance_of(cell, seg.exits)) {
        if (skip(cell, dist)) {
          k = pk;
          stopped = true;
          break;
        }
        continue;
      } else {
        unchecked = kUncheckedAfterOccupied;
      }
    }
    ++classified;
    const float v = sampler.interpolate(cell);
    const std::uint32_t i = std::uint32_t(lut.index(v));
    if (pending && settle(v, i)) {
      k = pk;
      stopped = true;
      break;
    }
    take(k, v, i);
  }
  // The run's last sample pairs with nothing (a lazy one is transparent).
  if (!stopped && pending && !lazy && run.add(left_taken ? adaptive_half(pc) : pc, ert)) {
    k = pk;
    stopped = true;
  }
  acc = run.result();
  counts.samples += classified;
  counts.skipped += skipped;
  return {k, stopped};
}

// A sample's colour tinted as the beams the ray is in now and shaded: what composite_hit_free_run
// makes of it. Out of line: called only where a ray is inside a beam or crosses one, it keeps the
// general segment step as small as without beams.
template <class Sampler>
[[gnu::noinline]] glm::vec3 beam_tinted_colour(const Sampler& sampler, const CompositeParams& p, const glm::vec3& dir_world,
                                               const glm::vec3& pos, const glm::vec4& c, const BeamInside& beams) {
  const glm::vec4 t = beams.tint.strength > 0.f ? beams.apply(c) : c;
  return glm::vec3(p.shading ? lit(sampler, p, dir_world, pos, t) : t);
}

// A hit-free run inside highlighted beams. Out of line, so that the runs of rays in no beam are
// inlined into composite_volume exactly as in a scene without beams. after_skip: as for
// composite_adaptive_run (the point run needs nothing of a skip before it).
template <class Model>
[[gnu::noinline]] StepEnd composite_tinted_run(const Model& model, const Segments& seg, const CompositeParams& p,
                                               const glm::vec3& dir_world, float next_hit_t, int k, bool after_skip,
                                               RayAccumulator& acc, MarchCounts& counts, const BeamInside& beams) {
  if constexpr (std::is_same_v<Model, TableModel<typename Model::voxel_type>>) {
    if (p.adaptive)
      return p.shading ? composite_adaptive_run<true, true>(model, seg, p, dir_world, next_hit_t, k, after_skip, acc, counts, beams)
                       : composite_adaptive_run<false, true>(model, seg, p, dir_world, next_hit_t, k, after_skip, acc, counts, beams);
  }
  return p.shading ? composite_hit_free_run<true, true>(model, seg, p, dir_world, next_hit_t, k, acc, counts, beams)
                   : composite_hit_free_run<false, true>(model, seg, p, dir_world, next_hit_t, k, acc, counts, beams);
}

// Segment k in general: possibly the short last one, possibly shaded, possibly split by
// surface hits (each part with the corrected opacity, or the naive merge without correction),
// each part tinted as the beams it lies in. Returns the last segment consumed (more than k after an empty-space skip) and whether the ray
// terminated.
template <class Model>
[[gnu::always_inline]] inline StepEnd composite_segment(const Model& model, const Segments& seg,
                                                        const CompositeParams& p, const VolumeSpan& span, int k,
                                                        HitCursor& hits, RayAccumulator& acc, MarchCounts& counts,
                                                        BeamInside& beams) {
  const auto& sampler = *model.sampler;
  const float s = seg.s;
  // Only the first (with a phase) and the last segment are short; deciding by index keeps
  // rounding in seg_start + s from making every segment "partial" (and paying a pow for it).
  const bool first_partial = k == 0 && seg.first_partial;
  const bool last_segment = k + 1 == seg.count;
  const float seg_start = first_partial ? seg.entry : seg.start(k);
  const float seg_end = last_segment ? seg.t1 : seg.start(k) + s;
  const float len = last_segment || first_partial ? seg_end - seg_start : s;
  const float mid = seg_start + 0.5f * len;
  const glm::vec3 pos = seg.o + mid * seg.d;
  const SampleCell cell = sampler.cells.locate(pos);
  const bool hit_here = hits.more() && hits.hits[hits.next].t < seg_end;
  glm::vec4 c(0.f);
  if (const std::uint8_t dist = p.ess ? p.ess->distance_of(cell, seg.exits) : 0) {
    // No hit, no opacity: the accumulator and the termination test are unchanged.
    if (!hit_here) return {skip_empty_bricks(seg, cell, dist, k, double(hits.next_t()), counts.skipped), false};
    ++counts.skipped;
  } else {
    c = model.classify(cell);
    ++counts.samples;
  }
  glm::vec3 rgb(p.shading ? lit(sampler, p, span.dir_world, pos, c) : c);
  if (beams.tint.strength > 0.f) rgb = beam_tinted_colour(sampler, p, span.dir_world, pos, c, beams);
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
      const std::uint32_t tint_changes = beams.changes;
      composite_surface(hit, p, span.dir_world, acc, beams);
      if (beams.changes != tint_changes) rgb = beam_tinted_colour(sampler, p, span.dir_world, pos, c, beams);
      cur = std::max(cur, hit.t);
    }
    const float rest = seg_end - cur;
    if (rest > 0.f && c.a > 0.f) acc.add(rgb, corrected_opacity(c.a, rest * inv_s));
  } else {
    const std::uint32_t tint_changes = beams.changes;
    while (hits.more() && hits.hits[hits.next].t < mid)
      composite_surface(hits.hits[hits.next++], p, span.dir_world, acc, beams);
    if (beams.changes != tint_changes) rgb = beam_tinted_colour(sampler, p, span.dir_world, pos, c, beams);
    acc.add(rgb, len < s ? corrected_opacity(c.a, len * inv_s) : c.a);
    while (hits.more() && hits.hits[hits.next].t < seg_end)
      composite_surface(hits.hits[hits.next++], p, span.dir_world, acc, beams);
  }
  return {k, terminates(acc, p)};
}

// The whole march, pre-integrated: each segment [boundary(k), boundary(k + 1)] classified from
// the samples at its two ends (the back one becomes the next segment's front), split at the
// surface hits inside it. Where the front lies in an empty brick, the segments that lie wholly
// in the empty cube around it and end before the next hit are passed over: the values along
// such a segment all lie in the ranges of empty bricks (the interpolated field is continuous),
// so the table gives exactly 0 for it and the image is bitwise the one without skipping.
// Returns the last segment composited and whether the ray terminated there.
template <class Model>
StepEnd composite_preintegrated(const Model& model, const Segments& seg, const CompositeParams& p,
                                const VolumeSpan& span, HitCursor& hits, RayAccumulator& acc, MarchCounts& counts,
                                BeamInside& beams) {
  using End = typename Model::End;
  const auto& sampler = *model.sampler;
  const CellLocator cells = sampler.cells;
  const EmptySpaceView* const ess = p.ess;
  const glm::vec3 o = seg.o, d = seg.d;
  const int count = seg.count;
  std::uint64_t samples = 0, skipped = 0;
  auto end_at = [&](float t, SampleCell& cell) {
    cell = cells.locate(o + t * d);
    ++samples;
    return model.end(cell);
  };
  bool have_front = false;
  End front{};
  SampleCell front_cell{};
  // As in composite_hit_free_run: after a front in an occupied brick the next few go unchecked.
  int unchecked = 0;
  StepEnd result{count - 1, false};
  for (int k = 0; k < count; ++k) {
    const float a = k == 0 ? seg.entry : seg.start(k);
    const float b = k + 1 == count ? seg.t1 : seg.start(k + 1);
    if (!have_front) {
      front = end_at(a, front_cell);
      have_front = true;
    }
    if (ess) {
      if (unchecked > 0) {
        --unchecked;
      } else if (const std::uint8_t dist = ess->distance_of(front_cell, seg.exits)) {
        // Segments k..m end by boundary(m + 1) <= min(exit, next hit), one segment of slack
        // for rounding (the brick exit is pulled in by 0.01 voxel already); an exit at
        // infinity, where the cube reaches a face of the volume, ends at the last segment.
        const double exit = EmptySpaceView::exit_t(front_cell, dist, seg.exits);
        const double limit = std::min(exit, double(hits.next_t()));
        const double x = std::min((limit - double(seg.t0)) * seg.inv_s_d - 2.0, double(count - 1));
        if (x >= double(k)) {
          const int m = int(x);
          skipped += std::uint64_t(m - k + 1);
          k = m;
          have_front = false;
          continue;
        }
      } else {
        unchecked = kUncheckedAfterOccupied;
      }
    }
    SampleCell back_cell;
    const End back = end_at(b, back_cell);
    const float len = b - a;
    // The midpoint, for shading and for label boundaries.
    auto mid = [&] {
      const SampleCell c = cells.locate(o + (a + 0.5f * len) * d);
      return std::pair<SampleCell, float>(c, sampler.interpolate(c));
    };
    auto part = [&](const End& f, const End& e, float l) {
      glm::vec4 c = model.segment(f, e, l, l * seg.inv_s, mid);
      if (beams.tint.strength > 0.f) c = beams.apply(c);  // the beams the part lies in
      if (p.shading && c.a > 0.f) {
        const glm::vec3 g = p.gradient_to_world * sampler.gradient(o + (a + 0.5f * len) * d);
        const float g_len = glm::length(g);
        if (g_len > 1e-6f && g_len < std::numeric_limits<float>::infinity())
          c = glm::vec4(p.phong.shade(glm::vec3(c), glm::dot(g, span.dir_world) / g_len), c.a);
      }
      acc.add(glm::vec3(c), c.a);
    };
    if (!(hits.more() && hits.hits[hits.next].t < b)) {
      part(front, back, len);
    } else if (p.opacity_correction) {
      float cur = a;
      End cur_end = front;
      while (hits.more() && hits.hits[hits.next].t < b) {
        const SurfaceHit& hit = hits.hits[hits.next++];
        if (hit.t > cur) {
          const End at_hit = model.between(front, back, (hit.t - a) / len);
          part(cur_end, at_hit, hit.t - cur);
          cur = hit.t;
          cur_end = at_hit;
        }
        composite_surface(hit, p, span.dir_world, acc, beams);
      }
      if (b > cur) part(cur_end, back, b - cur);
    } else {
      const float m = a + 0.5f * len;
      while (hits.more() && hits.hits[hits.next].t < m)
        composite_surface(hits.hits[hits.next++], p, span.dir_world, acc, beams);
      part(front, back, len);
      while (hits.more() && hits.hits[hits.next].t < b)
        composite_surface(hits.hits[hits.next++], p, span.dir_world, acc, beams);
    }
    if (terminates(acc, p)) {
      result = {k, true};
      break;
    }
    front = back;
    front_cell = back_cell;
  }
  counts.samples += samples;
  counts.skipped += skipped;
  return result;
}

}  // namespace compositing

// One ray: the surfaces before the volume, the march through it (hit-free runs and general
// segments, empty bricks skipped), the surfaces after it; early termination anywhere.
template <class Model>
RayAccumulator composite_volume(const Model* model, const VolumeSpan& span, const HitList& hit_list,
                                const CompositeParams& p, CompositeCounters& counters) {
  using namespace compositing;
  RayAccumulator acc;
  BeamInside beams;
  HitCursor hits{hit_list.hits, hit_list.count};
  if (model && span.t1 > span.t0) {
    if (composite_surfaces_before(span.t0, hits, p, span.dir_world, acc, beams)) {
      ++counters.rays_terminated_early;  // the volume was left
      return acc;
    }
    const Segments seg(span, p.step_mm, p.ess);
    MarchCounts counts;
    if (p.preintegrated) {
      const StepEnd end = composite_preintegrated(*model, seg, p, span, hits, acc, counts, beams);
      counts.flush(counters);
      if (end.terminated) {
        if (end.last + 1 < seg.count || hits.more()) ++counters.rays_terminated_early;
        return acc;
      }
    } else {
      constexpr bool table_model = std::is_same_v<Model, TableModel<typename Model::voxel_type>>;
      const bool adaptive = table_model && p.adaptive;
      // An empty-space skip by the general step (a phase-shortened first segment in an empty
      // brick) ended at the segment before the run: the adaptive run pairs that skip's last sample
      // with its own first, as the march without skipping does (composite_adaptive_run).
      bool after_skip = false;
      auto adaptive_run = [&](int k) -> StepEnd {
        if constexpr (table_model)
          return p.shading ? composite_adaptive_run<true, false>(*model, seg, p, span.dir_world, hits.next_t(), k, after_skip, acc, counts, beams)
                           : composite_adaptive_run<false, false>(*model, seg, p, span.dir_world, hits.next_t(), k, after_skip, acc, counts, beams);
        return {k, false};
      };
      for (int k = 0; k < seg.count; ++k) {
        // The hit-free runs take full segments only: a first segment shortened by the phase goes
        // through the general step.
        if (!p.reference_path && !(k == 0 && seg.first_partial)) {
          StepEnd run;
          if (beams.tint.strength > 0.f)
            run = composite_tinted_run(*model, seg, p, span.dir_world, hits.next_t(), k, after_skip, acc, counts, beams);
          else if (adaptive)
            run = adaptive_run(k);
          else
            run = p.shading ? composite_hit_free_run<true, false>(*model, seg, p, span.dir_world, hits.next_t(), k, acc, counts, beams)
                            : composite_hit_free_run<false, false>(*model, seg, p, span.dir_world, hits.next_t(), k, acc, counts, beams);
          k = run.last;
          if (run.terminated) {
            terminates(acc, p);  // closes the ray (mean fill)
            counts.flush(counters);
            ++counters.rays_terminated_early;  // the run ends before the last segment: samples were left
            return acc;
          }
          if (k == seg.count) break;  // an empty-space skip reached the end of the span
        }
        const StepEnd step = composite_segment(*model, seg, p, span, k, hits, acc, counts, beams);
        after_skip = step.last > k;  // only a skip takes more than one segment
        k = step.last;
        if (step.terminated) {
          counts.flush(counters);
          if (k + 1 < seg.count || hits.more()) ++counters.rays_terminated_early;
          return acc;
        }
      }
      counts.flush(counters);
    }
  }
  if (composite_surfaces_before(std::numeric_limits<float>::infinity(), hits, p, span.dir_world, acc, beams) &&
      hits.more())
    ++counters.rays_terminated_early;
  return acc;
}

namespace compositing {

// A ray through the classification table with point samples, in no highlighted beam: its march
// as composite_volume takes it (the surfaces before the volume, the first segment, shortened by
// the phase, the last and those holding a surface hit through the general step, the rest in
// hit-free runs, then the surfaces after the volume), cut into steps so that
// composite_interleaved_rays can take several rays in turns. The same arithmetic in the same
// order: the same bits.
template <bool Shaded, class Voxel>
struct InterleavedRay {
  using Model = TableModel<Voxel>;
  using Run = HitFreeRun<Shaded, false, Model>;
  const VolumeSpan* span = nullptr;
  Segments seg;
  RayAccumulator acc;
  MarchCounts counts;
  typename Run::Ray run;
  HitCursor hits{nullptr, 0};
  float next_hit_t = std::numeric_limits<float>::infinity();  // hits.next_t(), for the runs
  bool done = true;
  bool terminated_early = false;

  // No highlighted beam (composite_interleaved_rays' condition): the ray's beams never change.
  static BeamInside& beams(const Run& ctx) { return const_cast<BeamInside&>(ctx.beams); }

  void start(const Run& ctx, const VolumeSpan& sp, const HitList& hit_list) {
    span = &sp;
    acc = RayAccumulator{};
    counts = MarchCounts{};
    terminated_early = false;
    hits = HitCursor{hit_list.hits, hit_list.count};
    done = false;
    if (!(sp.t1 > sp.t0)) {
      after(ctx);
      return;
    }
    if (hits.more() && composite_surfaces_before(sp.t0, hits, ctx.p, sp.dir_world, acc, beams(ctx))) {
      terminated_early = true;  // the volume was left
      done = true;
      return;
    }
    next_hit_t = hits.next_t();
    if (ctx.ess && !hits.more() && sp.empty_before >= sp.t1) {
      // No occupied brick on the ray's stretch in the volume (every sample's midpoint lies before
      // t1): all its segments passed over, as the skips would.
      counts.skipped += std::uint64_t(Segments::count_of(sp, ctx.p.step_mm));
      done = true;
      return;
    }
    seg = Segments(sp, ctx.p.step_mm, ctx.p.ess);
    begin_at(ctx, ctx.ess ? pass_empty_front(seg, sp, double(next_hit_t), counts.skipped) : 0);
  }

  // The surfaces after the volume; the ray is done.
  void after(const Run& ctx) {
    done = true;
    if (hits.more())
      terminated_early = composite_surfaces_before(std::numeric_limits<float>::infinity(), hits, ctx.p,
                                                   span->dir_world, acc, beams(ctx)) &&
                         hits.more();
  }

  // composite_volume's loop from segment k: a hit-free run, or the general step first.
  [[gnu::always_inline]] void begin_at(const Run& ctx, int k) {
    if (k >= seg.count) after(ctx);
    else if (!(k == 0 && seg.first_partial)) run = typename Run::Ray(k, acc);
    else general(ctx, k);
  }

  // Segment k through the general step (the phase-shortened first one, the last one, or one
  // holding a surface hit). Out of line: a few times a ray.
  [[gnu::noinline]] void general(const Run& ctx, int k) {
    const StepEnd st = composite_segment(ctx.model, seg, ctx.p, *span, k, hits, acc, counts, beams(ctx));
    if (st.terminated) {
      terminated_early = st.last + 1 < seg.count || hits.more();
      done = true;
      return;
    }
    next_hit_t = hits.next_t();
    begin_at(ctx, st.last + 1);
  }

  [[gnu::always_inline]] void step(const Run& ctx) {
    if (ctx.step(seg, span->dir_world, next_hit_t, counts, run)) return;
    const StepEnd e = run.finish(acc, counts);
    if (e.terminated) {
      terminates(acc, ctx.p);  // closes the ray (mean fill)
      terminated_early = true;
      done = true;
    } else if (e.last == seg.count) {
      after(ctx);
    } else {
      general(ctx, e.last);
    }
  }

  void flush(CompositeCounters& c) const {
    counts.flush(c);
    if (terminated_early) ++c.rays_terminated_early;
  }
};

// The rays `which[0..n)` of `spans` (their surface hits in `hits`), kInterleavedRays at a time:
// each ray's march is a serial chain (the brick's distance, then the exit, then the next position
// and its brick; the voxels of a sample, then its table entry, then the next brick test) that
// keeps the core waiting on loads; the steps of several rays taken in turn overlap their chains.
// A ray that finishes hands its place to the next one. Results in out[which[i]].
// 4: the CT frame's fastest with 2 and 8 about as fast (docs/measurements.md).
inline constexpr int kInterleavedRays = 4;
template <bool Shaded, class Voxel>
[[gnu::noinline]] void composite_interleaved_rays(const TableModel<Voxel>& model, const VolumeSpan* spans,
                                                  const HitList* hits, const int* which, int n, const CompositeParams& p,
                                                  CompositeCounters& counters, RayAccumulator* out) {
  BeamInside no_beams;  // no beam highlighted: never changed
  const typename InterleavedRay<Shaded, Voxel>::Run ctx(model, p, no_beams);
  InterleavedRay<Shaded, Voxel> lane[kInterleavedRays];
  int ray_of[kInterleavedRays];
  int next = 0, live = 0;
  // Starts the next ray that needs steps in lane l (rays done at once are finished here); false
  // when none is left.
  auto refill = [&](int l) {
    while (next < n) {
      const int r = which[next++];
      lane[l].start(ctx, spans[r], hits[r]);
      if (!lane[l].done) {
        ray_of[l] = r;
        return true;
      }
      out[r] = lane[l].acc;
      lane[l].flush(counters);
    }
    ray_of[l] = -1;
    return false;
  };
  for (int l = 0; l < kInterleavedRays; ++l) live += refill(l) ? 1 : 0;
  while (live > 0) {
    for (int l = 0; l < kInterleavedRays; ++l) {
      if (ray_of[l] < 0) continue;
      lane[l].step(ctx);
      if (!lane[l].done) continue;
      out[ray_of[l]] = lane[l].acc;
      lane[l].flush(counters);
      if (!refill(l)) --live;
    }
  }
}

}  // namespace compositing

// composite_volume of n rays (spans[i], hits[i]) into out[i]: the same pixels. Under point
// classification through the table, the rays are taken several at a time
// (composite_interleaved_rays), those with surface hits too unless a beam is highlighted (a ray
// inside a beam takes its own tinted runs); the others one by one.
template <class Model>
void composite_volumes(const Model* model, const VolumeSpan* spans, const HitList* hits, int n,
                       const CompositeParams& p, CompositeCounters& counters, RayAccumulator* out) {
  using namespace compositing;
  constexpr bool table_model = std::is_same_v<Model, TableModel<typename Model::voxel_type>>;
  if constexpr (table_model) {
    if (model && !p.preintegrated && !p.adaptive && !p.reference_path) {
      for (int c0 = 0; c0 < n; c0 += kRowRays) {
        int which[kRowRays];
        int m = 0;
        for (int i = c0; i < std::min(n, c0 + kRowRays); ++i) {
          if (hits[i].count == 0 || !p.beam_slot_of_mesh) which[m++] = i;
          else out[i] = composite_volume(model, spans[i], hits[i], p, counters);
        }
        if (p.shading) composite_interleaved_rays<true>(*model, spans, hits, which, m, p, counters, out);
        else composite_interleaved_rays<false>(*model, spans, hits, which, m, p, counters, out);
      }
      return;
    }
  }
  for (int i = 0; i < n; ++i) out[i] = composite_volume(model, spans[i], hits[i], p, counters);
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
