#include "cli/scene_job.h"

#include "cli/options.h"

namespace rvx {

Result<RenderSettings> render_settings_from(const RenderChoices& c) {
  RenderJob job;
  // Through the options that set these fields: one list of accepted names.
  for (const auto& [field, value] :
       {std::pair{"method", c.method}, std::pair{"intersect", c.intersect}, std::pair{"classify", c.classify}}) {
    const OptionSpec* spec = option_for_field(field);
    if (auto why = spec->apply(job, value); !why.empty()) return Error{std::string("render.") + field + ": " + why};
  }
  RenderSettings& s = job.settings;
  s.cells = c.cells;
  s.step_mm = c.step_mm;
  s.ert_threshold = c.ert_threshold;
  s.opacity_correction = c.opacity_correction;
  s.empty_space_skipping = c.empty_space_skipping;
  s.shading = c.shading;
  s.refine_px = c.refine_px;
  s.refine_tolerance_levels = c.refine_tolerance_levels;
  if (auto why = s.validate()) return Error{"render." + why->message, why->field};
  return s;
}

RenderChoices render_choices_from(const RenderSettings& s) {
  RenderChoices c;
  c.method = to_string(s.method);
  c.intersect = to_string(s.intersect);
  c.cells = s.cells;
  c.step_mm = s.step_mm;
  c.ert_threshold = s.ert_threshold;
  c.opacity_correction = s.opacity_correction;
  c.empty_space_skipping = s.empty_space_skipping;
  c.shading = s.shading;
  c.classify = to_string(s.classify);
  c.refine_px = s.refine_px;
  c.refine_tolerance_levels = s.refine_tolerance_levels;
  return c;
}

Result<RenderJob> job_from_description(const SceneDescription& d) {
  auto settings = render_settings_from(d.render);
  if (!settings) return Error{settings.error_value()};
  RenderJob job;
  job.scene.demo = false;
  job.camera = d.camera;
  job.settings = *settings;
  return job;
}

void store_view(const RenderJob& job, SceneDescription& d) {
  d.camera = job.camera;
  d.render = render_choices_from(job.settings);
}

Result<SceneJob> scene_job_from_args(const std::vector<std::string>& args, OptionScope scope,
                                     const std::function<Result<SceneDescription>(const std::string&)>& read_scene,
                                     const std::function<Result<SceneDescription>(const SceneRequest&)>& describe) {
  auto job = parse_render_args(args, scope);
  if (!job) return Error{job.error()};
  SceneJob out;
  if (!job->scene_file.empty()) {
    auto read = read_scene(job->scene_file);
    if (!read) return Error{read.error()};
    auto start = job_from_description(*read);
    if (!start) return Error{job->scene_file + ": " + start.error()};
    job = parse_render_args(args, scope, &start.value());
    if (!job) return Error{job.error()};
    out.description = std::move(read.value());
  } else {
    auto described = describe(job->scene);
    if (!described) return Error{flag_message(described.error_value())};
    out.description = std::move(described.value());
  }
  out.job = std::move(job.value());
  store_view(out.job, out.description);
  return out;
}

}  // namespace rvx
