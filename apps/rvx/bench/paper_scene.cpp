#include "bench/paper_scene.h"

#include "bench/head_mesh.h"
#include "io/volume_io.h"

namespace rvx {

Result<Scene> load_paper_scene(const std::string& brain_path, const std::string& head_path) {
  auto brain = read_volume_file(brain_path);
  if (!brain) return Error{brain.error()};

  Scene scene;
  const auto [lo, hi] = brain->value_range();
  scene.transfer_function = *preset_transfer_function("mr-brain", lo, hi);
  scene.volume = std::move(brain.value());

  // The outer head surface at the paper's largest face count, from the mesh cache when present.
  auto heads = cached_head_meshes(head_path, HeadMeshParams{}, {kPaperHeadFaces});
  if (!heads) return Error{heads.error()};
  TriangleMesh skin = std::move(heads->front());
  skin.name = "head surface";
  skin.rgba = {0.93f, 0.75f, 0.65f, 0.2f};
  scene.meshes.push_back(std::move(skin));
  if (auto why = scene.validate(); !why.empty()) return Error{brain_path + ": " + why};
  return scene;
}

}  // namespace rvx
