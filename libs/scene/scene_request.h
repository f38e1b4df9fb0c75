#pragma once
// What to load for a scene: plain data filled by the command line or the application and turned
// into a Scene by io/scene_loader.
#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

namespace rvx {

struct MeshRequest {
  std::string path;
  std::optional<glm::vec3> color;  // 0..1
  std::optional<float> opacity;    // 0..1
};

struct SceneRequest {
  std::string volume_path;        // empty: no volume (unless demo)
  std::vector<MeshRequest> meshes;
  std::string transfer_function_path;  // empty: default for the volume
  bool demo = false;              // the embedded demo scene; files given are added to it
};

}  // namespace rvx
