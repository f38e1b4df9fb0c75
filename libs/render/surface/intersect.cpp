#include "render/surface/intersect.h"

#include <cmath>

namespace rvx {

BadouelFace prepare_badouel(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 n = glm::cross(b - a, c - a);
  BadouelFace f;
  f.normal = glm::vec3(n);
  const glm::vec3 v0(a);
  f.plane_d = -glm::dot(f.normal, v0);
  const glm::dvec3 an = glm::abs(n);
  const int k = (an.x >= an.y && an.x >= an.z) ? 0 : (an.y >= an.z ? 1 : 2);
  f.i1 = std::uint8_t(k == 0 ? 1 : 0);
  f.i2 = std::uint8_t(k == 2 ? 1 : 2);
  f.a1 = v0[f.i1];
  f.a2 = v0[f.i2];
  const double u1 = b[f.i1] - a[f.i1], v1 = b[f.i2] - a[f.i2];
  const double u2 = c[f.i1] - a[f.i1], v2 = c[f.i2] - a[f.i2];
  const double den = u1 * v2 - u2 * v1;
  if (den == 0.0 || !std::isfinite(1.0 / den)) {
    f.normal = glm::vec3(0.f);  // zero area where it is tested: never hit
    f.u1 = f.v1 = f.u2 = f.v2 = 0.f;
    return f;
  }
  f.u1 = float(u1 / den);
  f.v1 = float(v1 / den);
  f.u2 = float(u2 / den);
  f.v2 = float(v2 / den);
  return f;
}

}  // namespace rvx
