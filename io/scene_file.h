#pragma once
// Scene files: a SceneDescription as versioned JSON (schema: docs/scene_file.md). Data paths are
// stored relative to the scene file's folder when the data lie inside it, absolute otherwise, and
// read back relative to the file. Reading is strict: an unknown key, a wrong type, a value out of
// range or a newer version refuses the whole file with a message naming the file and the key;
// nothing is half-applied.
#include <string>

#include "scene/result.h"
#include "scene/scene_description.h"

namespace rvx {

Result<SceneDescription> read_scene_file(const std::string& path);
// Written atomically (the file appears only when complete).
Status write_scene_file(const std::string& path, const SceneDescription& description);

// The same on text; `folder` is what relative paths are taken against, `origin` names the text.
Result<SceneDescription> parse_scene_json(const std::string& text, const std::string& origin, const std::string& folder);
std::string scene_json(const SceneDescription& description, const std::string& folder);

}  // namespace rvx
