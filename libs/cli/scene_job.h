#pragma once
// Between a scene description (what a scene file stores) and a render job (what the options
// describe): the camera and the render settings. The choices are checked with the option table's
// own parsers, so a scene file's "render.method" accepts exactly what --method accepts.
#include <functional>
#include <string>
#include <vector>

#include "cli/options.h"
#include "cli/render_job.h"
#include "render/caster.h"
#include "scene/result.h"
#include "scene/scene_description.h"

namespace rvx {

// Errors name the description's fields ("render.method: expected brute, rects or grid, ...").
Result<RenderSettings> render_settings_from(const RenderChoices& choices);
RenderChoices render_choices_from(const RenderSettings& settings);

// The job `description` gives: its camera and render settings (scene options stay empty; the
// description says what to load).
Result<RenderJob> job_from_description(const SceneDescription& description);

// Stores the job's camera and render settings in `description`.
void store_view(const RenderJob& job, SceneDescription& description);

// The job and the scene the arguments give, for `rvx render` and the application alike: with
// --scene, the file's scene (read by `read_scene`) with the camera, rendering and output options
// over it; otherwise the scene the options describe (`describe`, the request's description).
// The description carries the job's camera and render settings. Errors are in the command
// line's terms (flags, or the scene file's name and key).
struct SceneJob {
  RenderJob job;
  SceneDescription description;
};
Result<SceneJob> scene_job_from_args(const std::vector<std::string>& args, OptionScope scope,
                                     const std::function<Result<SceneDescription>(const std::string&)>& read_scene,
                                     const std::function<Result<SceneDescription>(const SceneRequest&)>& describe);

}  // namespace rvx
