#pragma once
// Ray-triangle tests on faces prepared once per frame. Badouel's test (Graphics Gems, 1990), as
// the seed paper uses: intersect the face's plane, then test the point in the 2D projection that
// drops the normal's dominant axis.
#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

#include "scene/mesh.h"

namespace rvx {

enum class IntersectTest { badouel, watertight };
const char* to_string(IntersectTest test);

struct FloatRay {
  glm::vec3 origin;
  glm::vec3 dir;
  float t_min;
};

struct BadouelFace {
  glm::vec3 normal;  // not normalised; zero for a degenerate face (never hit)
  float plane_d;     // dot(normal, p) + plane_d = 0 on the plane
  glm::vec3 v0;
  std::uint8_t i1, i2;  // the two axes kept by the 2D projection
  float u1, v1, u2, v2; // edges v0->v1 and v0->v2 in those axes
};

// All faces of all meshes of a scene in world mm, concatenated: mesh m's faces are
// [first_face[m], first_face[m+1]).
struct PreparedFaces {
  std::vector<BadouelFace> faces;
  std::vector<glm::vec3> world_positions;  // 3 per face, for projection and other tests
  std::vector<std::uint32_t> mesh_of_face;
  std::vector<std::uint32_t> first_face;
  std::size_t size() const { return faces.size(); }
};

PreparedFaces prepare_faces(const std::vector<TriangleMesh>& meshes);

// True and t when the ray meets the face at t >= ray.t_min.
inline bool intersect_badouel(const BadouelFace& f, const FloatRay& ray, float& t_out) {
  const float denom = glm::dot(f.normal, ray.dir);
  if (denom == 0.f) return false;  // parallel to the plane, or degenerate face
  const float t = -(f.plane_d + glm::dot(f.normal, ray.origin)) / denom;
  if (!(t >= ray.t_min)) return false;
  const glm::vec3 p = ray.origin + t * ray.dir;
  const float u0 = p[f.i1] - f.v0[f.i1], v0 = p[f.i2] - f.v0[f.i2];
  float alpha, beta;
  if (f.u1 == 0.f) {
    if (f.u2 == 0.f) return false;
    beta = u0 / f.u2;
    if (!(beta >= 0.f && beta <= 1.f)) return false;
    if (f.v1 == 0.f) return false;
    alpha = (v0 - beta * f.v2) / f.v1;
  } else {
    const float den = f.v2 * f.u1 - f.u2 * f.v1;
    if (den == 0.f) return false;
    beta = (v0 * f.u1 - u0 * f.v1) / den;
    if (!(beta >= 0.f && beta <= 1.f)) return false;
    alpha = (u0 - beta * f.u2) / f.u1;
  }
  if (!(alpha >= 0.f && alpha + beta <= 1.f)) return false;
  t_out = t;
  return true;
}

}  // namespace rvx
