#pragma once
// The seed paper's kind of scene: an MR brain (Colin27, mricron-data) with a translucent head
// surface around it.
//
// The head surface here is an ellipsoid fitted to the head in `head_path` (second moments of the
// voxels above 15 % of the maximum: a solid ellipsoid has variance a^2/5 along each semi-axis
// a), a stand-in until the extracted, decimated head mesh (io/head_mesh) is used.
#include <string>

#include "scene/result.h"
#include "scene/scene.h"

namespace rvx {

inline constexpr const char* kColinBrain = "/usr/share/mricron/templates/ch2bet.nii.gz";
inline constexpr const char* kColinHead = "/usr/share/mricron/templates/ch2.nii.gz";

Result<Scene> load_paper_scene(const std::string& brain_path = kColinBrain,
                               const std::string& head_path = kColinHead);

}  // namespace rvx
