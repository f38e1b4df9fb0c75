#pragma once
// The seed paper's kind of scene: an MR brain (Colin27, mricron-data) with a translucent head
// surface around it.
//
// The head surface is the outer surface of `head_path` extracted and decimated to the paper's
// 9,184 faces by io/head_mesh (cached after the first run).
#include <string>

#include "scene/result.h"
#include "scene/scene.h"

namespace rvx {

inline constexpr const char* kColinBrain = "/usr/share/mricron/templates/ch2bet.nii.gz";
inline constexpr const char* kColinHead = "/usr/share/mricron/templates/ch2.nii.gz";
inline constexpr std::size_t kPaperHeadFaces = 9184;

Result<Scene> load_paper_scene(const std::string& brain_path = kColinBrain,
                               const std::string& head_path = kColinHead);

}  // namespace rvx
