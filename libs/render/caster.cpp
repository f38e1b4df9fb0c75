#include "render/caster.h"

#include <limits>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif
#include <algorithm>
#include <cmath>
#include <memory>

#include "render/frame_cache_parts.h"
#include "render/refine.h"
#include "render/surface/dispatch.h"
#include "render/surface/prepared_faces.h"
#include "render/timing.h"
#include "render/volume/compositor.h"
#include "render/volume/dispatch.h"
#include "scene/huge_pages.h"

namespace rvx {
namespace {

// The per-ray geometry timer: the time-stamp counter where there is one (a few ns a read, where
// two clock reads per ray would cost more than a grid ray's whole surface work), calibrated
// against the steady clock over the frame.
#if defined(__x86_64__) || defined(__i386__)
inline std::uint64_t ticks() { return __rdtsc(); }
#else
inline std::uint64_t ticks() {
  return std::uint64_t(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count());
}
#endif

struct ThreadState {
  RowHits row;
  CompositeCounters composite;
  std::uint64_t geometry_ticks = 0;
  std::uint64_t rays = 0;
  RefineCounts pixels;  // pixels_cast: of `rays`, those that wrote their own pixel
  RefineScratch refine;
};

// Everything the tiles read, fixed for the frame.
struct Frame {
  const Scene* scene = nullptr;
  View view;
  PreparedFaces owned_faces;
  const PreparedFaces* faces = &owned_faces;  // settings.prepared_faces when given
  std::vector<glm::vec4> mesh_rgba;
  ClassificationLut lut;
  CompositeParams params;
  glm::dmat4 world_to_index{1.0};
  glm::dvec3 box_hi{0.0};  // index-space box is [-0.5, box_hi]
  // Segmented volume: per-label classification (label_lookup.labels null when unsegmented).
  LabelClassification label_classes;
  LabelLookup label_lookup;
  FrameCache* cache = nullptr;  // settings.cache, else own_cache
  std::unique_ptr<FrameCache> own_cache;
  EmptySpaceView ess_view;
  const OccupiedDepth* occupied = nullptr;  // the pixels' occupied-brick depth bounds, when used
  std::vector<glm::vec3> face_normals;  // unit, world; only when shading
  // Beam highlighting (empty when no beam is highlighted): CompositeParams' tables.
  std::vector<std::int8_t> beam_slot_of_mesh;
  std::vector<BeamTint> beam_tints;
  // Pre-integrated classification: the scene's table and the labels' (from the cache).
  const PreIntegrationTable* pre = nullptr;
  const LabelPreIntegration* label_pre = nullptr;
  bool jitter = false;
};

// Unit world normals of the faces (zero for a degenerate face), for shading and beam crossings.
void set_face_normals(Frame& frame) {
  frame.face_normals.reserve(frame.faces->size());
  for (const auto& f : frame.faces->faces) {
    const float len = glm::length(f.normal);
    frame.face_normals.push_back(len > 0.f ? f.normal / len : glm::vec3(0.f));
  }
  frame.params.face_normal = frame.face_normals.data();
}

// The highlighted beams' slots and tints: each beam with highlighting on and a surface among the
// meshes gets a slot, up to kMaxHighlightedBeams.
void set_beam_highlighting(const Scene& scene, Frame& frame) {
  std::vector<int> slot_of_beam(scene.beams.size(), -1);
  std::vector<std::int8_t> slot_of_mesh(scene.meshes.size(), -1);
  for (std::size_t m = 0; m < scene.meshes.size(); ++m) {
    const int b = scene.meshes[m].beam;
    if (b < 0 || std::size_t(b) >= scene.beams.size()) continue;
    const Beam& beam = scene.beams[std::size_t(b)];
    if (!beam.highlight || !(beam.tint_strength > 0.f)) continue;
    if (slot_of_beam[std::size_t(b)] < 0) {
      if (frame.beam_tints.size() == std::size_t(kMaxHighlightedBeams)) continue;
      slot_of_beam[std::size_t(b)] = int(frame.beam_tints.size());
      frame.beam_tints.push_back({beam.color, std::min(beam.tint_strength, 1.f)});
    }
    slot_of_mesh[m] = std::int8_t(slot_of_beam[std::size_t(b)]);
  }
  if (frame.beam_tints.empty()) return;
  frame.beam_slot_of_mesh = std::move(slot_of_mesh);
  frame.params.beam_slot_of_mesh = frame.beam_slot_of_mesh.data();
  frame.params.beam_tint = frame.beam_tints.data();
  // The faces' normals decide entering or leaving; built here when not shading.
  if (frame.face_normals.empty()) set_face_normals(frame);
}

// The octants of the rays' index-space directions (bit o as in EmptySpaceMap::octant), for the
// octant distances the skips use. A perspective ray's direction is a positive multiple of a
// linear function of the pixel position, so each component's sign over the image is bounded by
// its signs at the image's corners. A ray whose octant is missed anyway (rounding at a sign
// change) skips by the cube distances: only slower.
unsigned ray_octants(const View& view, const glm::dmat4& world_to_index) {
  const glm::dmat3 m(world_to_index);
  unsigned up = 0, down = 0;  // per axis: some ray goes up / not up
  for (int corner = 0; corner < 4; ++corner) {
    const glm::dvec3 d = m * view.ray(corner & 1 ? view.width : 0, corner & 2 ? view.height : 0).dir;
    for (int a = 0; a < 3; ++a) (d[a] > 0.0 ? up : down) |= 1u << a;
  }
  unsigned mask = 0;
  for (int o = 0; o < 8; ++o) {
    bool fits = true;
    for (int a = 0; a < 3; ++a) fits = fits && ((o >> a & 1) ? up : down) >> a & 1u;
    if (fits) mask |= 1u << o;
  }
  return mask;
}

// Entry and exit of the ray in the volume's index-space box, slab method.
VolumeSpan volume_span(const Frame& f, const Ray& ray) {
  VolumeSpan span;
  span.dir_world = glm::vec3(ray.dir);
  const glm::dvec3 o = glm::dvec3(f.world_to_index * glm::dvec4(ray.origin, 1.0));
  const glm::dvec3 d = glm::dvec3(f.world_to_index * glm::dvec4(ray.dir, 0.0));
  double t0 = ray.t_min, t1 = 1e300;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < -0.5 || o[a] > f.box_hi[a]) return span;
      continue;
    }
    double ta = (-0.5 - o[a]) / d[a], tb = (f.box_hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t1 <= t0) return span;
  span.origin_idx = glm::vec3(o);
  span.dir_idx = glm::vec3(d);
  span.t0 = float(t0);
  span.t1 = float(t1);
  return span;
}

// refine.h's face rule with the grid's cell lists: the faces whose rectangles overlap the block
// are exactly those the corners met. Brute and rects have no cheap list of a block's faces.
bool grid_faces_cover_block(const ViewportGrid& grid, const RefinePoint* const c[4], const PixelRect& block) {
  std::uint32_t faces[kRefineMaxFaces];
  const int n = grid.faces_overlapping(block, faces, kRefineMaxFaces);
  if (n != c[0]->faces) return false;  // also -1: too many
  for (int f = 0; f < n; ++f)
    for (int k = 0; k < 4; ++k) {
      bool hit = false;
      for (int i = 0; i < n && !hit; ++i) hit = c[k]->face[i] == faces[f];
      if (!hit) return false;
    }
  return true;
}

template <IntersectTest Test, class Voxel, class Method>
void cast_tiles(const Frame& frame, const Method& method, const std::vector<Tile>& tiles, const PixelRect& bounds,
                const RenderSettings& settings, Image& image,
                tbb::enumerable_thread_specific<ThreadState>& states, std::atomic<bool>& cancelled) {
  std::unique_ptr<VolumeSampler<Voxel>> sampler;
  if (frame.scene->volume) sampler = std::make_unique<VolumeSampler<Voxel>>(*frame.scene->volume);
  // One model per frame: labels or the classification table (null: no volume).
  std::unique_ptr<TableModel<Voxel>> table_model;
  std::unique_ptr<LabelModel<Voxel>> label_model;
  if (sampler && frame.label_lookup.labels)
    label_model = std::make_unique<LabelModel<Voxel>>(LabelModel<Voxel>{sampler.get(), frame.label_lookup, frame.label_pre});
  else if (sampler)
    table_model = std::make_unique<TableModel<Voxel>>(TableModel<Voxel>{sampler.get(), &frame.lut, frame.pre});
  const bool has_faces = frame.faces->size() > 0;
  // Refinement where its face rule can be checked: without faces, or with the grid's cell lists.
  const int block = settings.refine_px;
  const bool refine = block > 0 && (!has_faces || std::is_same_v<Method, ViewportGrid>);
  const float tolerance = float(settings.refine_tolerance_levels / 255.0);

  // The volume part of rays[0, n) at pixels (xs[i], ys[i]), their surface hits already in
  // st.row.hits, composited: each pixel's colour over the background, and whether its ray meets
  // the volume's box.
  auto composite_rays = [&](ThreadState& st, const Ray* rays, const int* xs, const int* ys, int n, glm::vec4* rgba,
                            bool* in_box) {
    VolumeSpan spans[kRowRays];
    for (int i = 0; i < n; ++i) {
      if (sampler) spans[i] = volume_span(frame, rays[i]);
      else spans[i].dir_world = glm::vec3(rays[i].dir);
      if (frame.jitter) spans[i].phase = sampling_phase(xs[i], ys[i]);
      if (frame.occupied && frame.occupied->covers(xs[i], ys[i])) {
        spans[i].empty_before = frame.occupied->front[frame.occupied->at(xs[i], ys[i])];
      }
    }
    RayAccumulator acc[kRowRays];
    if (label_model) composite_volumes(label_model.get(), spans, st.row.hits, n, frame.params, st.composite, acc);
    else composite_volumes(table_model.get(), spans, st.row.hits, n, frame.params, st.composite, acc);
    const glm::vec3 bg = frame.scene->background;
    for (int i = 0; i < n; ++i) {
      rgba[i] = glm::vec4(acc[i].color + (1.f - acc[i].alpha) * bg, acc[i].alpha);
      in_box[i] = spans[i].t1 > spans[i].t0;
    }
    st.rays += std::uint64_t(n);
  };

  // Casts the rays of pixels (xs[i], ys[i]), i < n <= kRowRays, into *out[i]: what the block
  // decisions need.
  auto cast_points = [&](ThreadState& st, const int* xs, const int* ys, int n, RefinePoint* const* out) {
    Ray rays[kRowRays];
    FloatRay frays[kRowRays];
    for (int i = 0; i < n; ++i) {
      const int x = xs[i], y = ys[i];
      rays[i] = frame.view.pixel_ray(x, y);
      frays[i] = {glm::vec3(rays[i].origin), glm::vec3(rays[i].dir), float(rays[i].t_min)};
      st.row.hits[i].clear();
      if (has_faces) {
        const std::uint64_t g0 = ticks();
        method.template collect<Test>(x, y, frays[i], st.row.hits[i], st.row.counters);
        st.geometry_ticks += ticks() - g0;
      }
    }
    glm::vec4 rgba[kRowRays];
    bool in_box[kRowRays];
    composite_rays(st, rays, xs, ys, n, rgba, in_box);
    for (int i = 0; i < n; ++i) {
      RefinePoint& p = *out[i];
      p.rgba = rgba[i];
      p.in_box = in_box[i];
      const HitList& h = st.row.hits[i];
      p.faces = h.count > kRefineMaxFaces ? -1 : h.count;
      for (int k = 0; k < std::min(h.count, kRefineMaxFaces); ++k) p.face[k] = h.hits[k].face;
    }
  };

  // f(tile, thread state) for every tile, in parallel, started in centre-out order; stops when
  // the frame is cancelled.
  auto for_tiles = [&](auto&& f) {
    std::atomic<std::size_t> next{0};
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, tiles.size(), 1),
        [&](const tbb::blocked_range<std::size_t>& range) {
          ThreadState& st = states.local();
          for (std::size_t n = range.begin(); n != range.end(); ++n) {
            // Tiles start strictly in centre-out order whatever TBB's split of the range.
            const Tile& tile = tiles[next.fetch_add(1)];
            if (cancelled.load(std::memory_order_relaxed) ||
                (settings.cancel && settings.cancel->load(std::memory_order_relaxed))) {
              cancelled = true;
              return;
            }
            f(tile, st);
          }
        },
        tbb::simple_partitioner());
  };
  if (refine) {
    // The frame's block corners (pixels at multiples of `block` inside the bounds), cast once
    // each by the tile that holds them, before any tile decides its blocks.
    const BlockCorners corners = block_corners(frame.cache->parts().refine_corners, block, image.width, image.height);
    auto faces_cover = [&](const RefinePoint* const c[4], const PixelRect& r) {
      if constexpr (std::is_same_v<Method, ViewportGrid>) return grid_faces_cover_block(method, c, r);
      else return false;
    };
    const FacesCoverBlock check_faces = faces_cover;
    // This thread's batches of pixels, cast by cast_points.
    auto cast_for = [&](ThreadState& st) {
      return [&st, &cast_points](const int* xs, const int* ys, int n, RefinePoint* const* out) {
        cast_points(st, xs, ys, n, out);
      };
    };
    for_tiles([&](const Tile& tile, ThreadState& st) {
      auto cast = cast_for(st);
      cast_block_corners(tile, corners, RefineCaster{cast, has_faces, &check_faces}, image, st.pixels);
    });
    if (cancelled) return;
    for_tiles([&](const Tile& tile, ThreadState& st) {
      auto cast = cast_for(st);
      refine_tile(tile, bounds, corners, tolerance, RefineCaster{cast, has_faces, &check_faces}, st.refine, image,
                  st.pixels);
      if (settings.on_tile) settings.on_tile(tile);
    });
    return;
  }
  for_tiles([&](const Tile& tile, ThreadState& st) {
    Ray rays[kRowRays];
    FloatRay frays[kRowRays];
    for (int y = tile.y0; y <= tile.y1; ++y)
      for (int x0 = tile.x0; x0 <= tile.x1; x0 += kRowRays) {
        // The surface hits of a run of the row first, then each ray's compositing.
        const int n = std::min(kRowRays, tile.x1 - x0 + 1);
        for (int i = 0; i < n; ++i) {
          rays[i] = frame.view.pixel_ray(x0 + i, y);
          frays[i] = {glm::vec3(rays[i].origin), glm::vec3(rays[i].dir), float(rays[i].t_min)};
          st.row.hits[i].clear();
        }
        if (has_faces) {
          const std::uint64_t g0 = ticks();
          method.template collect_row<Test>(x0, y, n, frays, st.row.hits, st.row.counters);
          st.geometry_ticks += ticks() - g0;
        }
        int xs[kRowRays], ys[kRowRays];
        for (int i = 0; i < n; ++i) {
          xs[i] = x0 + i;
          ys[i] = y;
        }
        glm::vec4 rgba[kRowRays];
        bool in_box[kRowRays];
        composite_rays(st, rays, xs, ys, n, rgba, in_box);
        for (int i = 0; i < n; ++i) image.at(x0 + i, y) = rgba[i];
        st.pixels.pixels_cast += std::uint64_t(n);
      }
    if (settings.on_tile) settings.on_tile(tile);
  });
}

}  // namespace

std::optional<Error> RenderSettings::validate() const {
  if (!(step_mm >= 0.0) || !std::isfinite(step_mm)) return field_error("step_mm", "must be a positive number of mm");
  if (!(ert_threshold > 0.0 && ert_threshold <= 1.0)) return field_error("ert_threshold", "must lie in (0, 1]");
  if (cells < 0) return field_error("cells", "must be positive");
  if (tile_px <= 0) return field_error("tile_px", "must be positive");
  if (threads < 0) return field_error("threads", "must not be negative");
  if (refine_px != 0 && refine_px != 2 && refine_px != 4) return field_error("refine_px", "must be 0 (off), 2 or 4");
  if (!(refine_tolerance_levels >= 0.0 && refine_tolerance_levels <= 255.0))
    return field_error("refine_tolerance_levels", "must lie in [0, 255] (8-bit levels)");
  return std::nullopt;
}

const char* to_string(SegmentClassification c) {
  switch (c) {
    case SegmentClassification::point: return "point";
    case SegmentClassification::preintegrated: return "preintegrated";
    case SegmentClassification::adaptive: return "adaptive";
    case SegmentClassification::automatic: return "auto";
  }
  return "point";
}

double narrowest_band(const TransferFunction& tf) {
  // A band: opacity 0 at a control point, > 0 at the next ones, 0 again; its width is from the
  // first zero to the second.
  double narrowest = std::numeric_limits<double>::infinity();
  const auto& pts = tf.points;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    if (pts[i].rgba.a > 0.f || !(pts[i + 1].rgba.a > 0.f)) continue;
    std::size_t j = i + 1;
    while (j < pts.size() && pts[j].rgba.a > 0.f) ++j;
    if (j < pts.size()) narrowest = std::min(narrowest, pts[j].value - pts[i].value);
  }
  return narrowest;
}

namespace {
bool has_narrow_band(const TransferFunction& tf) {
  if (tf.points.size() < 2) return false;
  const double span = tf.points.back().value - tf.points.front().value;
  return narrowest_band(tf) < kNarrowBandFraction * span;
}
}  // namespace

double default_step_voxels(const TransferFunction& tf, SegmentClassification classify) {
  if (!has_narrow_band(tf)) return 0.5;
  return classify == SegmentClassification::adaptive ? kAdaptiveDefaultStepVoxels : 0.25;
}

SegmentClassification effective_classification(const Scene& scene, const RenderSettings& settings) {
  if (settings.classify != SegmentClassification::automatic) return settings.classify;
  return has_narrow_band(scene.transfer_function) && !scene.labels ? SegmentClassification::adaptive
                                                                   : SegmentClassification::point;
}

double effective_step_mm(const Scene& scene, const RenderSettings& settings) {
  if (settings.step_mm > 0.0) return settings.step_mm;
  return scene.volume ? default_step_voxels(scene.transfer_function, effective_classification(scene, settings)) *
                            scene.volume->geometry.min_spacing_mm()
                      : 1.0;
}

namespace {

// The frame, inside the arena render() made for it.
Result<RenderStats> render_frame(const Scene& scene, const Camera& camera, const RenderSettings& settings,
                                 Image& image, int threads) {
  if (auto why = camera.validate()) return *why;
  if (auto why = settings.validate()) return *why;
  std::size_t scene_faces = 0;
  for (const auto& m : scene.meshes) scene_faces += m.triangles.size();
  const bool use_prepared = settings.prepared_faces && settings.prepared_faces->size() == scene_faces &&
                            settings.prepared_faces->first_face.size() == scene.meshes.size() + 1;
  // With prepared faces the frame reads no mesh vertex (they were checked when the scene was
  // loaded, before the faces were prepared): walking a million of them per frame guarded nothing.
  if (auto why = scene.validate(/*mesh_geometry=*/!use_prepared); !why.empty()) return Error{why};

  const auto frame_start = Clock::now();
  const std::uint64_t frame_start_ticks = ticks();
  RenderStats stats;
  stats.width = std::uint64_t(camera.width);
  stats.height = std::uint64_t(camera.height);
  stats.method = to_string(settings.method);
  stats.intersect = to_string(settings.intersect);
  const SegmentClassification classify = effective_classification(scene, settings);
  stats.classify = to_string(classify);
  stats.jitter = settings.jitter;

  Frame frame;
  frame.scene = &scene;
  if (settings.cache) {
    frame.cache = settings.cache;
  } else {
    frame.own_cache = std::make_unique<FrameCache>();
    frame.cache = frame.own_cache.get();
  }
  if (use_prepared) {
    frame.faces = settings.prepared_faces;
  } else {
    const auto faces_start = Clock::now();
    frame.owned_faces = prepare_faces(scene.meshes);
    stats.faces_prepare_ms = ms_since(faces_start);
  }
  stats.faces = frame.faces->size();
  stats.beams = scene.beams.size();
  for (const auto& m : scene.meshes)
    if (m.beam >= 0) stats.beam_faces += m.triangles.size();
  auto add_name = [](std::string& list, const std::string& name) {
    if (name.empty() || ("," + list + ",").find("," + name + ",") != std::string::npos) return;
    list += (list.empty() ? "" : ",") + name;
  };
  for (const auto& b : scene.beams) {
    add_name(stats.plan_label, b.plan_label);
    add_name(stats.treatment_machine, b.machine);
  }
  // From the prepared mesh boxes: a million-vertex mesh is not walked again for its bounds.
  const BoundingSphere bounds = scene_bounds(scene, frame.faces);
  frame.view = make_view(camera, bounds.center, bounds.radius_mm);
  // The caller's pixels refilled when the size is the same: a fresh 4-8 MB buffer each frame
  // cost ~1,000 page faults (~3 ms) in warm frames until glibc's mmap threshold adapted.
  if (image.width == camera.width && image.height == camera.height &&
      image.pixels.size() == std::size_t(camera.width) * std::size_t(camera.height))
    std::fill(image.pixels.begin(), image.pixels.end(), glm::vec4(scene.background, 0.f));
  else {
    // A new buffer in huge pages where offered (scene/huge_pages.h): the first frame's 4-8 MB
    // then take a few page faults instead of ~1,000-2,000.
    Image fresh;
    fresh.width = camera.width;
    fresh.height = camera.height;
    fresh.pixels = advised_vector(std::size_t(camera.width) * std::size_t(camera.height), glm::vec4(scene.background, 0.f));
    image = std::move(fresh);
  }
  for (const auto& m : scene.meshes) frame.mesh_rgba.push_back(m.rgba);
  const double step = effective_step_mm(scene, settings);
  stats.step_mm = step;
  if (scene.volume) {
    const auto lut_start = Clock::now();
    frame.lut = ClassificationLut(scene.transfer_function, step);
    frame.world_to_index = scene.volume->geometry.world_to_index_matrix();
    frame.box_hi = glm::dvec3(scene.volume->geometry.dims) - 0.5;
    if (scene.labels) {
      frame.label_classes = make_label_classification(scene.labels->table, frame.lut, step);
      frame.label_lookup = {scene.labels->labels.data(), frame.label_classes.classes.data(),
                            std::uint32_t(frame.label_classes.classes.size())};
    }
    if (classify == SegmentClassification::preintegrated) {
      // Kept in the cache: rebuilt only when the classification changes.
      PreIntegrationCache& pre = frame.cache->parts().preintegration;
      frame.pre = &pre.table(scene.transfer_function);
      if (scene.labels) frame.label_pre = &pre.labels(scene.labels->table);
      frame.params.preintegrated = true;
    } else if (classify == SegmentClassification::adaptive && !scene.labels) {
      // Segmented volumes keep to point samples (the labels' masks are blended per sample).
      frame.params.adaptive = true;
    }
    stats.lut_ms = ms_since(lut_start);
    // Adaptive classification reads the bricks with or without skipping (its rule for pairs in
    // empty bricks keeps the two images the same).
    if (settings.empty_space_skipping || frame.params.adaptive) {
      EmptySpaceCache& ess = frame.cache->parts().empty_space;
      // The octants the view's rays need: with a new map, built beside its cube distances.
      const unsigned octants = settings.empty_space_skipping ? ray_octants(frame.view, frame.world_to_index) : 0u;
      const EmptySpaceMap& map = ess.get(*scene.volume, scene.labels ? &*scene.labels : nullptr, frame.lut,
                                         scene.labels ? &frame.label_classes : nullptr, octants);
      stats.bricks_ms = ess.last_bricks_ms;
      stats.occupancy_ms = ess.last_map_ms;
      stats.occupancy_ms += ess.prepare_octants(octants);
      frame.ess_view = view_of(map);
      if (settings.empty_space_skipping) frame.params.ess = &frame.ess_view;
      if (frame.params.adaptive) frame.params.adaptive_bricks = &frame.ess_view;
    }
    // Gradients are taken per index unit; world normals need the inverse transpose.
    const glm::dmat3 index_to_world(scene.volume->geometry.index_to_world_matrix());
    frame.params.gradient_to_world = glm::mat3(glm::transpose(glm::inverse(index_to_world)));
  }
  frame.params.shading = settings.shading;
  frame.params.reference_path = settings.reference_compositing;
  if (settings.shading) set_face_normals(frame);
  frame.params.lut = &frame.lut;
  frame.params.mesh_rgba = frame.mesh_rgba.data();
  frame.params.mesh_of_face = frame.faces->mesh_of_face.data();
  frame.params.step_mm = float(step);
  frame.params.ert_threshold = float(settings.ert_threshold);
  frame.params.opacity_correction = settings.opacity_correction;
  frame.params.ert_mean_fill = settings.ert_mean_fill;
  set_beam_highlighting(scene, frame);
  stats.beams_highlighted = frame.beam_tints.size();
  frame.jitter = settings.jitter;

  const PixelRect scene_rect = projected_scene_bounds(scene, frame.view, frame.faces);
  // The rays' occupied-brick depth bounds, for the interleaved point march that uses them.
  if (frame.params.ess && settings.empty_space_depth && !scene.labels && !frame.params.preintegrated && !frame.params.adaptive &&
      !frame.params.reference_path && !scene_rect.empty()) {
    const auto depth_start = Clock::now();
    EmptySpaceCache& ess = frame.cache->parts().empty_space;
    ess.prepare_shell();
    OccupiedDepth& depth = frame.cache->parts().occupied_depth;
    build_occupied_depth(ess.map(), frame.view, scene.volume->geometry.index_to_world_matrix(), scene_rect.x0,
                         scene_rect.y0, scene_rect.x1, scene_rect.y1, depth);
    frame.occupied = &depth;
    stats.occupied_depth_ms = ms_since(depth_start);
  }
  const std::vector<Tile> tiles = render_tiles(scene_rect, camera.width, camera.height, settings);

  const auto surface_start = Clock::now();
  SurfaceMethodSet methods{{}, frame.cache->parts().rects, frame.cache->parts().grid};
  stats.cells = methods.prepare(settings.method, *frame.faces, frame.view, settings.cells);
  stats.surface_prepare_ms = ms_since(surface_start);
  stats.preprocess_ms = ms_since(frame_start);

  tbb::enumerable_thread_specific<ThreadState> states;
  std::atomic<bool> cancelled{false};
  stats.threads = threads;
  methods.visit(settings.method, [&](const auto& method) {
    with_intersect_test(settings.intersect, [&](auto test) {
      with_voxel_type(scene.volume ? &*scene.volume : nullptr, [&](auto voxel) {
        cast_tiles<decltype(test)::value, typename decltype(voxel)::type>(frame, method, tiles, scene_rect, settings, image,
                                                                          states, cancelled);
      });
    });
  });
  if (cancelled) return Error{"rendering was cancelled"};

  std::uint64_t geometry_ticks = 0, pixels_cast = 0;
  for (const ThreadState& st : states) {
    stats.rays += st.rays;
    stats.rays_interpolated += st.pixels.rays_interpolated;
    pixels_cast += st.pixels.pixels_cast;
    stats.samples += st.composite.samples;
    stats.samples_skipped += st.composite.samples_skipped;
    stats.rays_terminated_early += st.composite.rays_terminated_early;
    stats.pixel_rect_tests += st.row.counters.pixel_rect_tests;
    stats.ray_face_tests += st.row.counters.ray_face_tests;
    stats.intercepted_faces += st.row.counters.intercepted_faces;
    stats.hits_dropped += st.row.dropped();
    geometry_ticks += st.geometry_ticks;
  }
  stats.rays_skipped = stats.width * stats.height - pixels_cast - stats.rays_interpolated;
  stats.render_ms = ms_since(frame_start);
  const double frame_ticks = double(ticks() - frame_start_ticks);
  if (frame_ticks > 0.0) stats.geometry_ms = double(geometry_ticks) * stats.render_ms / frame_ticks;
  return stats;
}

}  // namespace

std::vector<Tile> render_tiles(const PixelRect& bounds, int width, int height, const RenderSettings& settings) {
  // Refinement's blocks lie on the viewport's grid, and so do its tiles (of a multiple of 4 pixels).
  const bool refine = settings.refine_px > 0;
  return centre_out_tiles(bounds, width, height, refine ? (settings.tile_px + 3) / 4 * 4 : settings.tile_px, refine);
}

Result<RenderStats> render(const Scene& scene, const Camera& camera, const RenderSettings& settings,
                           Image& image) {
  // The whole frame runs in one arena of `threads`, its preparation too: the empty-space bricks
  // and the surface cells are built with parallel_for, which outside the arena ran on every core
  // whatever settings.threads said (so threads = 1 still started TBB workers; found by TSan).
  const int threads = settings.threads > 0 ? settings.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  std::optional<Result<RenderStats>> result;
  arena.execute([&] { result.emplace(render_frame(scene, camera, settings, image, threads)); });
  return std::move(*result);
}

}  // namespace rvx
