#include "io/paper_scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

#include "io/volume_io.h"

namespace rvx {

Result<Scene> load_paper_scene(const std::string& brain_path, const std::string& head_path) {
  auto brain = read_volume_file(brain_path);
  if (!brain) return Error{brain.error()};
  auto head = read_volume_file(head_path);
  if (!head) return Error{head.error()};

  Scene scene;
  const auto [lo, hi] = brain->value_range();
  scene.transfer_function = *preset_transfer_function("mr-brain", lo, hi);
  scene.volume = std::move(brain.value());

  const double threshold = 0.15 * head->value_range().second;
  const VolumeGeometry& g = head->geometry;
  glm::dvec3 sum(0.0), sum_sq(0.0);
  double count = 0.0;
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
        if (head->value(i, j, k) > threshold) {
          const glm::dvec3 p = g.index_to_world({double(i), double(j), double(k)});
          sum += p;
          sum_sq += p * p;
          count += 1.0;
        }
  if (count < 100.0) return Error{head_path + ": too few head voxels to fit a head surface"};
  const glm::dvec3 mean = sum / count;
  const glm::dvec3 semi = glm::sqrt(5.0 * glm::max(sum_sq / count - mean * mean, glm::dvec3(1.0)));

  TriangleMesh skin = make_sphere(glm::dvec3(0.0), 1.0, 40, 80);
  skin.name = "head (ellipsoid fit)";
  skin.rgba = {0.93f, 0.75f, 0.65f, 0.2f};
  skin.transform = glm::scale(glm::translate(glm::dmat4(1.0), mean), semi);
  scene.meshes.push_back(std::move(skin));
  if (auto why = scene.validate(); !why.empty()) return Error{brain_path + ": " + why};
  return scene;
}

}  // namespace rvx
