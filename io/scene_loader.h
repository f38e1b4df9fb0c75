#pragma once
// One scene description, shared by `rvx` and the application: what to load and how to place it.
#include <optional>
#include <string>
#include <vector>

#include "scene/result.h"
#include "scene/scene.h"
#include "scene/scene_request.h"

namespace rvx {

Result<Scene> load_scene(const SceneRequest& request);

}  // namespace rvx
