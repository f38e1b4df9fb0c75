#pragma once
// Synthetic scenes with analytic answers, shared by the render tests.
#include <cmath>
#include <functional>

#include "scene/scene.h"

namespace rvx::testing {

// A cube of n^3 1-mm voxels centred on the origin (world box [-n/2, n/2]^3), voxel values f(p).
inline Volume field_volume(int n, const std::function<float(const glm::dvec3&)>& f) {
  Volume v;
  v.geometry.dims = {n, n, n};
  v.geometry.spacing_mm = {1.0, 1.0, 1.0};
  v.geometry.origin_mm = glm::dvec3(-0.5 * (n - 1));
  std::vector<float> voxels(v.geometry.voxel_count());
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        voxels[v.geometry.linear_index(i, j, k)] = f(v.geometry.index_to_world({double(i), double(j), double(k)}));
  v.voxels = std::move(voxels);
  return v;
}

// Opacity a per mm (colour rgb) where the field is >= 0, transparent where < 0; the step between
// is 0.02 wide so that the boundary sits at the field's zero within 0.01.
inline TransferFunction inside_table(float a, glm::vec3 rgb = glm::vec3(1.f)) {
  TransferFunction tf;
  tf.opacity_unit_distance_mm = 1.0;
  tf.points = {{-0.01, glm::vec4(rgb, 0.f)}, {0.01, glm::vec4(rgb, a)}};
  return tf;
}

// Opacity of a homogeneous path of length L with opacity a per unit (1 mm).
inline double path_opacity(double a, double length_mm) { return 1.0 - std::pow(1.0 - a, std::max(length_mm, 0.0)); }

}  // namespace rvx::testing
