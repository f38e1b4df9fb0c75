#include <filesystem>
#include <iostream>

#include "commands.h"
#include "io/atomic_file.h"
#include "io/png.h"
#include "io/scene_loader.h"
#include "progress.h"
#include "render/caster.h"
#include "cli/options.h"

namespace rvx::cmd {

int render(const Args& args) {
  for (const auto& a : args)
    if (a == "--help" || a == "-h") {
      std::cout << "usage: rvx render [options] -o OUT.png\n"
                   "Without --volume or --mesh, renders the embedded demo scene.\n\n"
                << render_options_usage();
      return 0;
    }
  auto job = parse_render_args(args);
  if (!job) return fail(job.error());
  if (job->output_path.empty()) return fail("-o: an output file is required");
  if (auto why = check_output_path(job->output_path, "png"); !why.empty()) return fail("-o: " + why);
  if (!job->stats_path.empty())
    if (auto why = check_output_path(job->stats_path, "json"); !why.empty()) return fail("--stats: " + why);

  Result<Scene> scene = Error{""};
  {
    ProgressBar bar;  // a DICOM series can take a while
    scene = load_scene(job->scene, bar.control());
  }
  if (!scene) return fail(scene.error_value());

  Image image;
  auto stats = rvx::render(*scene, job->camera, job->settings, image);
  if (!stats) return fail(stats.error_value());

  // The PNG and the stats appear together or not at all.
  const Rgb8Image out{image.width, image.height, image.to_rgb8()};
  const std::string json = stats->to_json();
  std::vector<PendingOutput> outputs{
      {job->output_path, [&](const std::string& temp) { return write_png_file(temp, out, job->output_path); }}};
  if (!job->stats_path.empty())
    outputs.push_back({job->stats_path, [&](const std::string& temp) { return write_text_file(temp, json, job->stats_path); }});
  if (auto st = write_together(outputs); !st) return fail(st.error_value());
  std::cout << "wrote " << std::filesystem::absolute(job->output_path).string() << " (" << image.width
            << "x" << image.height << ", " << stats->method << ", " << stats->rays << " rays, "
            << stats->render_ms << " ms)\n";
  return 0;
}

}  // namespace rvx::cmd
