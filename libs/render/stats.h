#pragma once
// What one frame cost, counted as the seed paper's Table 1 counts it.
#include <cstdint>
#include <string>

namespace rvx {

struct RenderStats {
  std::uint64_t width = 0, height = 0;
  std::uint64_t rays = 0;            // rays cast (inside the projected scene bounds)
  std::uint64_t rays_skipped = 0;    // pixels outside the projected bounds: background, no ray
  // Pixels filled from their block's corners by image-space refinement (RenderSettings::refine_px)
  // instead of a ray; `rays` then also counts a block corner on a tile's far edge once more for
  // the tile beside it, which casts it again.
  std::uint64_t rays_interpolated = 0;
  std::uint64_t samples = 0;         // volume samples classified and composited
  std::uint64_t samples_skipped = 0; // samples passed over by empty-space skipping
  std::uint64_t rays_terminated_early = 0;
  std::uint64_t pixel_rect_tests = 0;   // pixel-inside-bounding-rectangle tests
  std::uint64_t ray_face_tests = 0;     // ray-triangle intersection tests
  std::uint64_t intercepted_faces = 0;  // ray-triangle intersections found
  std::uint64_t hits_dropped = 0;       // hits beyond a ray's hit-list capacity (farthest dropped)
  std::uint64_t faces = 0;
  std::uint64_t beams = 0;              // radiotherapy beams in the scene
  std::uint64_t beam_faces = 0;         // of `faces`, those of the beams' surfaces
  std::uint64_t beams_highlighted = 0;  // beams whose anatomy is tinted (surface hits decide inside)
  std::string plan_label;               // RTPlanLabel(s) the beams come from, comma separated
  std::string treatment_machine;        // TreatmentMachineName(s), comma separated
  std::uint64_t cells = 0;              // viewport cells (grid method)
  std::string method;
  std::string intersect;
  std::string classify;  // point or preintegrated
  bool jitter = false;
  double step_mm = 0.0;
  double preprocess_ms = 0.0;  // everything before the rays: the parts below and the view
  // One-time work, done in this frame only when nothing kept it from an earlier one (0 when
  // reused): the faces prepared (no RenderSettings::prepared_faces), the empty-space bricks (per
  // volume), their occupancy and distances (per classification transparency), the classification
  // table baked for the step.
  double faces_prepare_ms = 0.0;
  double bricks_ms = 0.0;
  double occupancy_ms = 0.0;
  double lut_ms = 0.0;
  double surface_prepare_ms = 0.0;  // per frame: projection, rectangles, cell lists
  double occupied_depth_ms = 0.0;   // per frame: the rays' occupied-brick depth bounds (and, once per map, its shell)
  double geometry_ms = 0.0;    // intersection work, summed over threads (CPU time)
  double render_ms = 0.0;      // wall time of the whole frame, pre-processing included
  int threads = 0;

  std::string to_json() const;
};

}  // namespace rvx
