#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <vector>

#include "cli/options.h"
#include "cli/scene_job.h"
#include "commands.h"
#include "io/atomic_file.h"
#include "io/file_types.h"
#include "io/png.h"
#include "io/scene_file.h"
#include "io/scene_loader.h"
#include "io/secondary_capture.h"
#include "progress.h"
#include "render/caster.h"
#include "render/frame_cache.h"
#include "render/surface/prepared_faces.h"
#include "render/timing.h"
#include "scene/volume_bricks.h"

namespace rvx::cmd {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int render(const Args& args) {
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << "usage: rvx render [options] -o OUT.png|OUT.dcm\n"
                   "       rvx render --scene FILE.rvxscene [camera, rendering options] -o OUT.png\n"
                   "       rvx render [options] --save-scene FILE.rvxscene\n"
                   "Without --volume, --mesh or --scene, renders the embedded demo scene.\n\n"
                << render_options_usage();
      return 0;
    }
  // The scene: a scene file, or the one the options describe; either way one description, which
  // --save-scene stores and which is rendered.
  auto scene_job = scene_job_from_args(args, OptionScope::render, read_scene_file, describe_request);
  if (!scene_job) return fail(scene_job.error());
  const RenderJob* job = &scene_job->job;
  SceneDescription& description = scene_job->description;

  if (job->output_path.empty() && job->save_scene_path.empty())
    return fail("-o: an output file is required (or --save-scene)");
  const bool dicom = !job->output_path.empty() && file_extension(job->output_path) == "dcm";
  static constexpr const char* kImageExtensions[] = {"png", "dcm"};
  if (!job->output_path.empty())
    if (auto why = check_output_path(job->output_path, kImageExtensions); !why.empty()) return fail("-o: " + why);
  if (!job->stats_path.empty())
    if (auto why = check_output_path(job->stats_path, "json"); !why.empty()) return fail("--stats: " + why);
  if (!job->save_scene_path.empty())
    if (auto why = check_output_path(job->save_scene_path, kSceneFileExtension); !why.empty())
      return fail("--save-scene: " + why);

  // The worker threads start while the files load, as an application starts its pool at
  // launch: otherwise the first frame waits for them (a few ms, more on a busy machine).
  tbb::parallel_for(0, 4 * std::max(1, job->settings.threads > 0 ? job->settings.threads : tbb::this_task_arena::max_concurrency()),
                    [](int) {});
  const auto load_start = Clock::now();
  Result<LoadedScene> loaded = Error{""};
  {
    ProgressBar bar;  // a DICOM series can take a while
    loaded = load_scene(description, bar.control());
  }
  if (!loaded) {
    if (!job->scene_file.empty()) return fail(job->scene_file + ": " + loaded.error());
    return fail(loaded.error_value());
  }
  const double load_ms = ms_since(load_start);
  if (!job->save_scene_path.empty()) {
    if (auto st = write_scene_file(job->save_scene_path, description); !st) return fail(st.error());
    std::cout << "wrote " << std::filesystem::absolute(job->save_scene_path).string() << "\n";
  }
  if (job->output_path.empty()) return 0;
  const Scene* scene = &loaded->scene;

  // The frames of one view, as the application renders them: faces prepared once (they do not
  // depend on the view), one FrameCache. The first frame's time includes the faces' preparation
  // and whatever one-time work the caster does in it (bricks, occupancy, tables).
  RenderSettings settings = job->settings;
  FrameCache cache;
  settings.cache = &cache;
  Camera camera = job->camera;
  Image image, first_image;
  RenderStats first;
  std::vector<double> frame_ms, frame_cpu_ms;  // wall; process CPU time (all threads)
  PreparedFaces faces;
  double faces_prepare_ms = 0.0;
  for (int n = 0; n < job->repeat; ++n) {
    const auto frame_start = Clock::now();
    const std::clock_t cpu_start = std::clock();
    if (n == 0 && !scene->meshes.empty()) {
      if (auto why = scene->validate(); !why.empty()) return fail(why);
      faces = prepare_faces(scene->meshes);
      settings.prepared_faces = &faces;
      faces_prepare_ms = ms_since(frame_start);
    }
    camera.azimuth_deg = job->camera.azimuth_deg + double(n) * job->turn_deg;
    auto stats = rvx::render(*scene, camera, settings, image);
    if (!stats) return fail(stats.error_value());
    frame_ms.push_back(ms_since(frame_start));
    frame_cpu_ms.push_back(1000.0 * double(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    if (n == 0) {
      first = *stats;
      first.faces_prepare_ms = faces_prepare_ms;
      if (job->repeat > 1) first_image = image;
    }
  }
  if (job->repeat > 1) image = std::move(first_image);

  const Rgb8Image out{image.width, image.height, image.to_rgb8()};
  std::string text;
  if (!job->stats_path.empty()) {
    // The first frame's counts and times (what a single render reports, same text), then the run's.
    text = first.to_json();
    text.erase(text.find_last_not_of(" \n}") + 1);
    auto add = [&](const char* key, const nlohmann::json& value) { text += ",\n  \"" + std::string(key) + "\": " + value.dump(); };
    add("load_ms", load_ms);
    // Of load_ms: the volume's brick ranges, built by the reader while it read the voxels.
    const Volume* volume = scene->volume ? &*scene->volume : nullptr;
    add("load_bricks_ms", volume && volume->bricks ? volume->bricks->build_ms : 0.0);
    add("frames", job->repeat);
    add("turn_deg", job->turn_deg);
    add("first_frame_ms", frame_ms.front());
    add("one_time_ms", first.faces_prepare_ms + first.bricks_ms + first.occupancy_ms + first.lut_ms);
    if (frame_ms.size() > 1) {
      const std::vector<double> warm(frame_ms.begin() + 1, frame_ms.end());
      add("warm_median_ms", median(warm));
      add("warm_min_ms", *std::min_element(warm.begin(), warm.end()));
      add("warm_median_cpu_ms", median(std::vector<double>(frame_cpu_ms.begin() + 1, frame_cpu_ms.end())));
    } else {
      add("warm_median_ms", nullptr);
      add("warm_min_ms", nullptr);
      add("warm_median_cpu_ms", nullptr);
    }
    add("frame_ms", frame_ms);
    add("frame_cpu_ms", frame_cpu_ms);
    text += "\n}\n";
  }
  // The image (PNG or Secondary Capture) and the stats appear together or not at all.
  std::vector<PendingOutput> outputs;
  if (dicom) {
    const auto info = secondary_capture_info(description, scene->volume ? &*scene->volume : nullptr);
    outputs.push_back({job->output_path, [&, info](const std::string& temp) {
                         return write_secondary_capture_file(temp, out, info, job->output_path);
                       }});
  } else {
    outputs.push_back({job->output_path, [&](const std::string& temp) { return write_png_file(temp, out, job->output_path); }});
  }
  if (!job->stats_path.empty())
    outputs.push_back({job->stats_path, [&](const std::string& temp) { return write_text_file(temp, text, job->stats_path); }});
  if (auto st = write_together(outputs); !st) return fail(st.error_value());
  std::cout << "wrote " << std::filesystem::absolute(job->output_path).string() << " (" << image.width << "x"
            << image.height << ", " << first.method << ", " << first.rays << " rays, " << frame_ms.front() << " ms";
  if (frame_ms.size() > 1)
    std::cout << "; " << frame_ms.size() - 1 << " warm frames, median "
              << median(std::vector<double>(frame_ms.begin() + 1, frame_ms.end())) << " ms";
  std::cout << ")\n";
  return 0;
}

}  // namespace rvx::cmd
