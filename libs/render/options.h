#pragma once
// The render options, declared once: `rvx render` parses them from its arguments and the
// application builds the same RenderJob from its controls, with the same names and defaults.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "render/caster.h"
#include "scene/camera.h"
#include "scene/result.h"
#include "scene/scene_request.h"

namespace rvx {

struct RenderJob {
  SceneRequest scene;
  Camera camera;
  RenderSettings settings;
  std::string output_path;  // -o
  std::string stats_path;   // --stats
};

struct OptionSpec {
  const char* name;   // "--size"
  const char* value;  // "WxH", or nullptr for a flag
  const char* help;
  // Applies the value; returns an empty string or what is wrong with the value.
  std::function<std::string(RenderJob&, const std::string&)> apply;
};

const std::vector<OptionSpec>& render_option_specs();
// Errors name the option and the problem, e.g. "--size: expected WxH, got '0x5'".
Result<RenderJob> parse_render_args(const std::vector<std::string>& args);
std::string render_options_usage();

// "#RRGGBB" -> colour in 0..1.
std::optional<glm::vec3> parse_hex_color(const std::string& text);
// Whole-string number parsing; nullopt on trailing junk, NaN or overflow.
std::optional<double> parse_number(const std::string& text);
std::optional<int> parse_int(const std::string& text);

}  // namespace rvx
