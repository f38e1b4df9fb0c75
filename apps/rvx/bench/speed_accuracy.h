#pragma once
// The speed-accuracy study behind `rvx chart speed-accuracy`: one scene rendered with every
// combination of sample step, opacity correction, empty-space skipping and early-termination
// threshold, and with pre-integrated classification and the per-pixel jitter, timed (median of
// repeats) and compared with a reference rendered at 1/16 voxel; VTK's CPU ray caster on the
// same scene, view and reference when its peer runs (scenes without meshes).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "bench/chart_svg.h"
#include "render/caster.h"
#include "scene/camera.h"
#include "scene/result.h"
#include "scene/scene.h"

namespace rvx {

struct SpeedAccuracyConfig {
  double step_voxels = 0.5;  // in units of the smallest voxel spacing
  bool opacity_correction = true;
  bool ess = true;
  double ert = 0.99;
  SegmentClassification classify = RenderSettings().classify;
  bool jitter = RenderSettings().jitter;
  int refine_px = 0;  // image-space refinement's block (RenderSettings::refine_px); 0: off
  double refine_tolerance_levels = RenderSettings().refine_tolerance_levels;
  std::string label() const;  // "1/2v oc ess .99", "1/2v oc ess .99 pre jit", "1v oc ess .99 auto jit r4t3"
};

// Steps 4, 2, 1, 1/2, 1/4 voxel x correction on/off x ESS on/off x ERT 1.0/0.99/0.9 with the
// default classification and jitter (60), then the same steps with correction, ESS and ERT 0.99
// for the other three of point/pre-integrated x fixed phase/jitter (15).
// ... and the adaptive classification at the same steps (5), and image-space refinement (blocks
// of 2 and 4 at steps 1, 1/2, 1/4 with the default classification, and blocks of 4 at
// tolerances 2 and 6 at 1/2 and 1 voxel: 10): 95 in all.
std::vector<SpeedAccuracyConfig> speed_accuracy_configs();
// `rvx chart --quick`: steps 1, 1/2, 1/4 with correction and ERT 0.99: the default, the other
// phase, pre-integrated and adaptive (with skipping, and adaptive without it to compare
// bitwise), and point without skipping or ERT (18); and refinement in blocks of 4 at steps 1
// and 1/2 (2).
std::vector<SpeedAccuracyConfig> speed_accuracy_quick_configs();

class VtkPeer;

struct SpeedAccuracyRow {
  std::string scene;
  std::string peer;  // empty: ours; else the peer ("VTK 9.1.0"), config.step_voxels its step
  double default_step_voxels = 0.5;  // the scene's default step (default_step_voxels of its table)
  SpeedAccuracyConfig config;
  double step_mm = 0.0;
  double median_ms = 0.0, min_ms = 0.0;  // of the chosen time basis (SpeedAccuracyOptions::cpu_time)
  double median_wall_ms = 0.0, median_cpu_ms = 0.0;
  // Against the reference, over pixels the reference or the image covers, RGB in 0..1, in %.
  double rmse_pct = 0.0, max_abs_pct = 0.0;
  // The wood-grain rings of a fixed sampling phase: the error's part that neighbouring pixels
  // share once its 9 x 9 local mean is taken out (signed root of the lag-1 autocovariance, %).
  // Rings wider than 4 pixels count; pixel-to-pixel noise (what jitter turns them into) gives
  // 0 or less.
  double ring_pct = 0.0;
  std::uint64_t samples = 0, samples_skipped = 0, rays_terminated_early = 0;
  double ert_change_pct = 0.0;   // largest change against the same settings with ERT 1.0
  bool same_as_without_ess = true;  // ESS on: bitwise the image of ESS off
  double ess_build_ms = 0.0;        // building the scene's min/max bricks, once (not in median_ms)
};

struct SpeedAccuracyOptions {
  Camera camera;
  int repeats = 3;
  int threads = 0;
  double reference_step_voxels = 1.0 / 16.0;
  // Time by the process's CPU time instead of wall time: on a shared machine the wall time of a
  // frame depends on everyone else's load, its CPU time much less (use with threads = 1).
  bool cpu_time = false;
  std::vector<SpeedAccuracyConfig> configs = speed_accuracy_configs();
  std::function<void(const std::string&)> progress;  // one line per configuration
  // VTK's vtkFixedPointVolumeRayCastMapper at `vtk_steps_voxels` on the same view and reference
  // (scenes without meshes: the peer renders volumes only); null: not measured.
  VtkPeer* vtk = nullptr;
  // Called with the reference (label "reference") and each configuration's last image, e.g. to
  // write the images a reader compares.
  std::function<void(const std::string& scene, const std::string& label, const Image&)> image;
  std::vector<double> vtk_steps_voxels = {2.0, 1.0, 0.5, 0.25};
};

// The error metrics of an image against the reference (RGB in 0..1, in %), over the pixels
// either covers (alpha > 0).
struct ImageErrorPct {
  double rmse = 0.0, max_abs = 0.0, ring = 0.0;
};
ImageErrorPct speed_accuracy_error(const Image& image, const Image& reference);

Result<std::vector<SpeedAccuracyRow>> measure_speed_accuracy(const std::string& scene_name, const Scene& scene,
                                                             const SpeedAccuracyOptions& options);

std::string speed_accuracy_csv(const std::vector<SpeedAccuracyRow>& rows);
// Lines a reader needs: per scene the default setting's error and time, the ESS+ERT speed-up,
// the fastest setting under 0.5 % RMSE, the rings with and without jitter, and VTK's points.
std::vector<std::string> speed_accuracy_summary(const std::vector<SpeedAccuracyRow>& rows);
// Per scene two panels (RMSE, max error) of time against error, Pareto fronts marked.
Chart speed_accuracy_chart(const std::vector<SpeedAccuracyRow>& rows, std::vector<std::string> notes,
                           bool cpu_time = false);

}  // namespace rvx
