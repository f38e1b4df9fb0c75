#pragma once
// JSON forms of volume geometry shared by `rvx info` and `rvx series`.
#include <nlohmann/json.hpp>

#include "scene/volume.h"

namespace rvx::cmd {

// "+ 0.0" turns -0.0 (from RAS -> LPS flips) into 0.0 for readable output.
inline nlohmann::json vec_json(const glm::dvec3& v) { return {v.x + 0.0, v.y + 0.0, v.z + 0.0}; }

// dims, spacing_mm, origin_mm and direction (row-major 3x3, LPS; columns are the i, j, k axes).
inline nlohmann::json geometry_json(const VolumeGeometry& g) {
  nlohmann::json j;
  j["dims"] = {g.dims.x, g.dims.y, g.dims.z};
  j["spacing_mm"] = vec_json(g.spacing_mm);
  j["origin_mm"] = vec_json(g.origin_mm);
  nlohmann::json dir = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) dir.push_back({g.direction[0][r] + 0.0, g.direction[1][r] + 0.0, g.direction[2][r] + 0.0});
  j["direction"] = dir;
  return j;
}

}  // namespace rvx::cmd
