#include "io/scene_loader.h"

#include "io/mesh_io.h"
#include "io/transfer_function_io.h"
#include "io/volume_io.h"
#include "scene/demo_scene.h"

namespace rvx {

Result<Scene> load_scene(const SceneRequest& request, const LoadControl* control) {
  Scene scene;
  if (request.demo) scene = make_demo_scene();
  if (request.volume_path.empty() && !request.series_uid.empty())
    return Error{"--series " + request.series_uid + ": needs a --volume DICOM folder"};
  if (!request.volume_path.empty()) {
    auto volume = read_volume(request.volume_path, request.series_uid, control);
    if (!volume) return Error{volume.error()};
    scene.volume = std::move(volume.value());
    const auto [lo, hi] = scene.volume->value_range();
    scene.transfer_function = default_transfer_function(lo, hi, scene.volume->modality);
  }
  if (!request.transfer_function_path.empty()) {
    auto tf = read_transfer_function(request.transfer_function_path);
    if (!tf) return Error{tf.error()};
    scene.transfer_function = std::move(tf.value());
  }
  for (const auto& m : request.meshes) {
    auto mesh = read_mesh_file(m.path);
    if (!mesh) return Error{mesh.error()};
    if (m.color) {
      mesh->rgba.r = m.color->r;
      mesh->rgba.g = m.color->g;
      mesh->rgba.b = m.color->b;
    }
    if (m.opacity) mesh->rgba.a = *m.opacity;
    if (!m.transform.empty()) {
      auto placement = parse_mesh_transform(m.transform);
      if (!placement) return Error{m.path + ": " + placement.error()};
      mesh->transform = *placement;
    }
    scene.meshes.push_back(std::move(mesh.value()));
  }
  if (auto why = scene.validate(); !why.empty()) return Error{why};
  return scene;
}

}  // namespace rvx
