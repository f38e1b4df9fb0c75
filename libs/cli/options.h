#pragma once
// The render options, declared once: `rvx render` parses them from its arguments and the
// application from its own, with the same names, values and defaults. Each option names the
// field it sets, so that errors from the scene loader and the renderer (which speak of fields,
// e.g. "step_mm") reach the user as flags ("--step").
#include <functional>
#include <string>
#include <vector>

#include "cli/render_job.h"
#include "scene/result.h"

namespace rvx {

// The table's sections, in its order: what to load, how to look at it, how to render it, where
// results go.
enum class OptionGroup { scene, camera, rendering, outputs };
// Who takes an option: both `rvx render` and the application, or the application only.
enum class OptionScope { render, application };

struct OptionSpec {
  const char* name;   // "--size"
  const char* field;  // what it sets, as errors name it: "camera.size", "step_mm"
  const char* value;  // "WxH", or nullptr for a flag
  const char* help;
  // Applies the value; returns an empty string or what is wrong with the value.
  std::function<std::string(RenderJob&, const std::string&)> apply;
  OptionGroup group = OptionGroup::scene;  // set by the table's sections
  OptionScope scope = OptionScope::render;
};

const std::vector<OptionSpec>& render_option_specs();
const OptionSpec* find_option(const std::string& name);
const OptionSpec* option_for_field(const std::string& field);

// The job the arguments describe (no arguments: the embedded demo). Errors name the option and
// the problem, e.g. "--size: expected WxH, got '0x5'". Whether an output is required is the
// caller's business (rvx render needs -o, the application does not). `scope` application also
// takes the application's own options (--screenshot, --window-shot).
//
// With `over_scene` (the job a scene file gives, see cli/scene_job.h) the arguments change that
// job: camera, rendering and output options override the scene's, and the scene options (what to
// load) are refused, since the scene file says what to load.
Result<RenderJob> parse_render_args(const std::vector<std::string>& args, OptionScope scope = OptionScope::render,
                                    const RenderJob* over_scene = nullptr);

// `error` in the command line's terms: its field, and any field it names, as the flag.
std::string flag_message(const Error& error);

std::string render_options_usage(OptionScope scope = OptionScope::render);

}  // namespace rvx
