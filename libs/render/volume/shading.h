#pragma once
// Lighting of volume samples (gradient normals) and mesh faces (face normals).
#include <cmath>

#include <glm/glm.hpp>

namespace rvx {

// Headlight Phong (light at the eye, so the half vector is the view direction); two-sided.
struct PhongParams {
  float ambient = 0.3f, diffuse = 0.7f, specular = 0.25f, shininess = 24.f;
  glm::vec3 shade(const glm::vec3& rgb, float n_dot_v) const {
    const float d = std::abs(n_dot_v);
    return glm::min(rgb * (ambient + diffuse * d) + glm::vec3(specular * std::pow(d, shininess)),
                    glm::vec3(1.f));
  }
};

}  // namespace rvx
