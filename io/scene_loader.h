#pragma once
// One scene description, shared by `rvx` and the application: what to load and how to place it.
#include <optional>
#include <string>
#include <vector>

#include "io/load_control.h"
#include "scene/result.h"
#include "scene/scene.h"
#include "scene/scene_request.h"

namespace rvx {

// `control` reports progress of (and can cancel) a long volume load such as a DICOM series.
Result<Scene> load_scene(const SceneRequest& request, const LoadControl* control = nullptr);

}  // namespace rvx
