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
  // Placement into patient space: "t=x,y,z;r=rx,ry,rz;s=k" or a 4x4 matrix file; empty: the
  // file is in patient mm already. Parsed by io/mesh_io (parse_mesh_transform).
  std::string transform;
};

struct SceneRequest {
  std::string volume_path;        // empty: no volume (unless demo); file or DICOM folder
  std::string series_uid;         // DICOM series (or "UID#n" stack) to load; empty: the only one
  bool strict_spacing = false;    // refuse variable DICOM slice spacing instead of resampling it
  std::vector<MeshRequest> meshes;
  std::string transfer_function_path;  // a preset name (ct-bone, ...) or a JSON file; empty: default
  std::optional<double> window, level;  // remap the table, or a greyscale ramp (see classification.h)
  std::string labels_path;              // label volume (NIfTI), resampled onto the volume's grid
  std::string label_table_path;         // JSON, or mricron .txt (+ .lut) / .lut; empty: see loader
  std::optional<glm::vec3> background;  // 0..1; default black
  bool demo = false;              // the embedded demo scene; files given are added to it
};

}  // namespace rvx
