#pragma once
// The hybrid ray caster: volume samples and mesh intersections merged along every ray.
#include <atomic>
#include <functional>
#include <optional>

#include "render/image.h"
#include "render/stats.h"
#include "render/surface/methods.h"
#include "render/tiles.h"
#include "scene/camera.h"
#include "scene/result.h"
#include "scene/scene.h"

namespace rvx {

class FrameCache;
struct PreparedFaces;

// How a segment of the ray is classified: by one sample at its midpoint (`point`), or from the
// samples at its two ends, integrating the table between them (`preintegrated`, Engel, Kraus and
// Ertl 2001; catches thin shells and narrow table bands that point samples step over), or
// `adaptive`: point samples, and between two neighbouring samples whose values lie on different
// linear pieces of the table (a band, a shell's edge) or whose opacities differ by more than
// kAdaptiveOpacityChange, point sub-samples at a quarter or an eighth of the step
// (compositor.h, composite_adaptive_run).
// `automatic` (the default, "auto"): adaptive for a table with a narrow band (kNarrowBandFraction)
// on a volume without labels, at kAdaptiveDefaultStepVoxels; point elsewhere
// (effective_classification).
enum class SegmentClassification { point, preintegrated, adaptive, automatic };
const char* to_string(SegmentClassification c);

struct RenderSettings {
  SurfaceMethod method = SurfaceMethod::grid;
  IntersectTest intersect = IntersectTest::badouel;
  int cells = 0;             // viewport cells for the grid method; 0: heuristic
  // prepare_faces(scene.meshes) made once for a scene rendered many times (it does not depend on
  // the view), after the scene was validated; nullptr, or a count that does not match the scene:
  // prepared per frame.
  const PreparedFaces* prepared_faces = nullptr;
  double step_mm = 0.0;      // volume sample step; 0: default_step_voxels (half a voxel, a quarter for narrow bands)
  double ert_threshold = 0.99;  // early ray termination; 1.0 switches it off
  bool opacity_correction = true;
  // A ray stopped by early termination is closed with the mean colour it has so far (colour /
  // alpha, alpha 1) instead of dropping the rest: the error stays within 1 - threshold either
  // way, and where what lies behind resembles what is in front (tissue) it is far smaller.
  bool ert_mean_fill = true;
  bool empty_space_skipping = true;  // same image either way; off only to measure
  // With empty_space_skipping: each ray's march starts where an occupied brick can first lie on
  // it (per-pixel bounds from the occupied bricks' projected boxes, render/volume/occupied_depth.h).
  // Same image and counts either way; off only to measure.
  bool empty_space_depth = true;
  bool shading = false;              // gradient Phong for volume samples, face-normal Phong for meshes
  SegmentClassification classify = SegmentClassification::automatic;
  // A per-pixel phase of the sampling start (deterministic, see sampling_phase): the contour
  // rings a fixed phase draws on every iso-surface become fine noise. On by default: it costs
  // nothing per sample and the chart's error is the same or lower (docs/classification.md).
  bool jitter = true;
  // Every volume sample one at a time through the compositor's general step: the reference its
  // fast paths are tested against (the same image, bit for bit); off except to test and measure.
  // The general step samples points: under adaptive classification (and auto where it picks
  // adaptive) this renders the point image, so compare with `classify = point`.
  bool reference_compositing = false;
  // Keeps the empty-space bricks and the surface buffers between frames (see frame_cache.h);
  // null: built afresh for each frame.
  FrameCache* cache = nullptr;
  // Image-space adaptive refinement (Levoy 1990): 0 casts every pixel's ray (the default); 2 or 4
  // casts the corners of the viewport's B x B pixel blocks first and fills a block bilinearly from
  // its corners when they agree (colour and alpha within refine_tolerance_levels of 8-bit levels,
  // all in the volume's box or none, every face whose rectangle overlaps the block met by all four
  // corners, grid method only), else casts it (B = 4: its 2 x 2 sub-blocks decided again). A
  // feature narrower than a block between corners of equal colour is lost (README).
  int refine_px = 0;
  double refine_tolerance_levels = 3.0;
  int threads = 0;           // 0: all cores
  int tile_px = 16;          // with refine_px: rounded up to a multiple of 4
  // Checked between tiles: set it to abandon the frame (render returns an error).
  const std::atomic<bool>* cancel = nullptr;
  // Called after each finished tile, from a worker thread, in centre-out order of start.
  std::function<void(const Tile&)> on_tile;

  // What is wrong with the settings, naming the field; nullopt when they can be used.
  std::optional<Error> validate() const;
};

// The tiles render() casts for `settings` inside the scene's projected `bounds`, centre out:
// of settings.tile_px, or with refinement of a multiple of 4 on the viewport's grid.
std::vector<Tile> render_tiles(const PixelRect& bounds, int width, int height, const RenderSettings& settings);

// Renders `scene` seen by `camera` into `image` (resized; pixels outside the scene's projected
// bounds get the background). Returns the frame's counts and times, or why it could not render.
Result<RenderStats> render(const Scene& scene, const Camera& camera, const RenderSettings& settings,
                           Image& image);

// The step the caster uses for `settings` on `scene`: settings.step_mm, or by default half the
// smallest voxel spacing, a quarter where the scene's table has a narrow band (below).
double effective_step_mm(const Scene& scene, const RenderSettings& settings);

// The narrowest band of a table: control points whose opacity rises from 0 and falls back to 0,
// its width from the first zero to the second (value units); +infinity when there is none (a
// table whose opacity only rises, as ct-bone or mr-brain).
double narrowest_band(const TransferFunction& tf);
// A band narrower than this fraction of the table's value span is stepped over by point samples
// at half a voxel where the data's edges are steep (the demo's 90-190 HU tumour band, 5 % of its
// table: 1.21 % RMSE at 1/2 voxel, 0.30 % at 1/4; docs/classification.md), so the default step
// is then a quarter voxel.
inline constexpr double kNarrowBandFraction = 0.1;
// The classification `settings.classify` resolves to on `scene` (automatic: adaptive for a
// narrow-band table without labels, point elsewhere; the others as they are).
SegmentClassification effective_classification(const Scene& scene, const RenderSettings& settings);
// The default step of automatic (adaptive) classification on a narrow-band table, in voxels:
// on the demo 0.238 % RMSE against point at 1/4 voxel's 0.298 %, in 0.8x its time
// (docs/classification.md).
inline constexpr double kAdaptiveDefaultStepVoxels = 1.0;
// The default step in units of the smallest voxel spacing for a classification (the effective
// one): 0.5; for a narrow band 0.25, or kAdaptiveDefaultStepVoxels with adaptive classification.
double default_step_voxels(const TransferFunction& tf,
                           SegmentClassification classify = SegmentClassification::point);

}  // namespace rvx
