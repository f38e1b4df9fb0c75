#include <filesystem>
#include <iostream>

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

namespace rvx::cmd {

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
  if (!job->output_path.empty())
    if (auto why = check_output_path(job->output_path, dicom ? "dcm" : "png"); !why.empty())
      return fail("-o: " + why + (dicom ? "" : " (or .dcm for DICOM)"));
  if (!job->stats_path.empty())
    if (auto why = check_output_path(job->stats_path, "json"); !why.empty()) return fail("--stats: " + why);
  if (!job->save_scene_path.empty())
    if (auto why = check_output_path(job->save_scene_path, "rvxscene"); !why.empty()) return fail("--save-scene: " + why);

  Result<LoadedScene> loaded = Error{""};
  {
    ProgressBar bar;  // a DICOM series can take a while
    loaded = load_scene(description, bar.control());
  }
  if (!loaded) {
    if (!job->scene_file.empty()) return fail(job->scene_file + ": " + loaded.error());
    return fail(loaded.error_value());
  }
  if (!job->save_scene_path.empty()) {
    if (auto st = write_scene_file(job->save_scene_path, description); !st) return fail(st.error());
    std::cout << "wrote " << std::filesystem::absolute(job->save_scene_path).string() << "\n";
  }
  if (job->output_path.empty()) return 0;

  const Scene& scene = loaded->scene;
  Image image;
  auto stats = rvx::render(scene, job->camera, job->settings, image);
  if (!stats) return fail(stats.error_value());

  Rgb8Image out{image.width, image.height, image.to_rgb8()};
  if (dicom) {
    const auto info = secondary_capture_info(description, scene.volume ? &*scene.volume : nullptr);
    if (auto st = write_secondary_capture(job->output_path, out, info); !st) return fail(st.error_value());
  } else {
    if (auto st = write_png(job->output_path, out); !st) return fail(st.error_value());
  }
  if (!job->stats_path.empty())
    if (auto st = write_text_atomically(job->stats_path, stats->to_json()); !st) return fail(st.error_value());
  std::cout << "wrote " << std::filesystem::absolute(job->output_path).string() << " (" << image.width
            << "x" << image.height << ", " << stats->method << ", " << stats->rays << " rays, "
            << stats->render_ms << " ms)\n";
  return 0;
}

}  // namespace rvx::cmd
