#pragma once
// One render as the command line and the application describe it: what to load, how to look at
// it, how to render it, and where the results go.
#include <string>

#include "render/caster.h"
#include "scene/camera.h"
#include "scene/scene_request.h"

namespace rvx {

struct RenderJob {
  SceneRequest scene;
  Camera camera;
  RenderSettings settings;
  std::string output_path;  // the image; empty: none asked for
  std::string stats_path;   // the frame's counts and times as JSON; empty: none
};

}  // namespace rvx
