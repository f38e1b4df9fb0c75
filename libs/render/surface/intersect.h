#pragma once
// Ray-triangle tests on faces prepared once per frame.
// Badouel's test (Graphics Gems, 1990), as the seed paper uses: intersect the face's plane, then
// test the point in the 2D projection that drops the normal's dominant axis. Not watertight: a ray
// through a shared edge or vertex can miss both faces or hit both.
// Woop, Benthin and Wald's watertight test (JCGT 2013): vertices are moved into a frame where the
// ray runs along +z from the origin, and the three 2D edge functions decide. A shared edge gives
// exactly opposite edge functions in its two faces, so no ray slips between them; an edge
// function that is exactly zero is resolved by a symbolic perturbation of the ray (below), so a
// ray through a shared edge or vertex counts exactly one of the faces of each sheet.
#include <glm/glm.hpp>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>


namespace rvx {

struct FloatRay {
  glm::vec3 origin;
  glm::vec3 dir;
  float t_min;
};

// Per-ray constants of the watertight test: axis permutation and shear.
struct WatertightRay {
  glm::vec3 origin;
  int kx, ky, kz;
  float sx, sy, sz;
  float t_min;
};

inline WatertightRay make_watertight_ray(const FloatRay& ray) {
  WatertightRay r;
  r.origin = ray.origin;
  r.t_min = ray.t_min;
  const glm::vec3 a = glm::abs(ray.dir);
  r.kz = (a.x >= a.y && a.x >= a.z) ? 0 : (a.y >= a.z ? 1 : 2);
  r.kx = (r.kz + 1) % 3;
  r.ky = (r.kx + 1) % 3;
  if (ray.dir[r.kz] < 0.f) std::swap(r.kx, r.ky);  // keep the winding
  r.sx = ray.dir[r.kx] / ray.dir[r.kz];
  r.sy = ray.dir[r.ky] / ray.dir[r.kz];
  r.sz = 1.f / ray.dir[r.kz];
  return r;
}

struct BadouelFace {
  glm::vec3 normal;  // not normalised; zero for a degenerate face (never hit)
  float plane_d;     // dot(normal, p) + plane_d = 0 on the plane
  float a1, a2;      // vertex 0 in the two axes kept by the 2D projection
  // Edges v0->v1 (u1, v1) and v0->v2 (u2, v2) in those axes, each divided by u1 v2 - u2 v1, so
  // the barycentrics are two products each (zero for a degenerate face).
  float u1, v1, u2, v2;
  std::uint8_t i1, i2;  // the kept axes
};

BadouelFace prepare_badouel(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

// True and t when the ray meets the face at t >= ray.t_min.
// The division by n.dir is deferred to accepted hits: the plane point's 2D coordinates and the
// barycentrics are carried scaled by |n.dir|, so a miss (most tests) costs no division.
inline bool intersect_badouel(const BadouelFace& f, const FloatRay& ray, float& t_out) {
  const float denom = glm::dot(f.normal, ray.dir);
  if (denom == 0.f) return false;  // parallel to the plane, or degenerate face
  const float num = -(f.plane_d + glm::dot(f.normal, ray.origin));
  const float ad = std::abs(denom);
  const float sn = denom > 0.f ? num : -num;  // t * |denom|
  if (!(sn >= ray.t_min * ad)) return false;
  // (p - v0) * |denom| in the two kept axes, p = origin + t dir.
  const float u0 = (ray.origin[f.i1] - f.a1) * ad + sn * ray.dir[f.i1];
  const float v0 = (ray.origin[f.i2] - f.a2) * ad + sn * ray.dir[f.i2];
  // Both barycentrics by Cramer's rule over one denominator. (Graphics Gems divides by u1 when
  // it is non-zero, which blows up rounding when u1 is merely tiny and accepts points far
  // outside sliver faces.)
  const float beta = v0 * f.u1 - u0 * f.v1;  // beta * |denom|
  if (!(beta >= 0.f && beta <= ad)) return false;
  const float alpha = u0 * f.v2 - v0 * f.u2;
  if (!(alpha >= 0.f && alpha + beta <= ad)) return false;
  t_out = num / denom;
  return true;
}

namespace detail {

// Edge function of P->Q at the origin: twice the signed area of (P, Q, origin). Exactly negated
// when the edge is walked the other way, which is what makes the test watertight. A float zero
// is re-evaluated in double (float products are exact there), so the sign is exact.
inline float edge_function(float px, float py, float qx, float qy) {
  const float e = px * qy - py * qx;
  if (e != 0.f) return e;
  const double d = double(px) * double(qy) - double(py) * double(qx);
  return d > 0.0 ? 1e-30f : (d < 0.0 ? -1e-30f : 0.f);
}

// An exactly-zero edge function: the ray's origin lies on the edge's line. Decide as if the
// origin were moved by (eps^2, eps), eps -> 0+: inside iff the edge function there has the
// orientation's sign. Each point of a tessellated sheet then belongs to exactly one face.
inline bool zero_edge_inside(float px, float py, float qx, float qy, bool positive) {
  const float dx = qx - px, dy = qy - py;
  const bool perturbed_positive = dx != 0.f ? dx > 0.f : dy < 0.f;
  return perturbed_positive == positive;
}

}  // namespace detail

// True and t when the ray meets the triangle (a, b, c) at t >= ray.t_min. Degenerate and
// edge-on faces (zero projected area) are never hit.
inline bool intersect_watertight(const WatertightRay& r, const glm::vec3& a, const glm::vec3& b,
                                 const glm::vec3& c, float& t_out) {
  const glm::vec3 A = a - r.origin, B = b - r.origin, C = c - r.origin;
  const float ax = A[r.kx] - r.sx * A[r.kz], ay = A[r.ky] - r.sy * A[r.kz];
  const float bx = B[r.kx] - r.sx * B[r.kz], by = B[r.ky] - r.sy * B[r.kz];
  const float cx = C[r.kx] - r.sx * C[r.kz], cy = C[r.ky] - r.sy * C[r.kz];
  const float e0 = detail::edge_function(bx, by, cx, cy);  // weight of a
  const float e1 = detail::edge_function(cx, cy, ax, ay);  // weight of b
  const float e2 = detail::edge_function(ax, ay, bx, by);  // weight of c
  const bool any_neg = e0 < 0.f || e1 < 0.f || e2 < 0.f;
  const bool any_pos = e0 > 0.f || e1 > 0.f || e2 > 0.f;
  if (any_neg == any_pos) return false;  // outside, or zero area in the ray's view
  const bool positive = any_pos;
  if (e0 == 0.f && !detail::zero_edge_inside(bx, by, cx, cy, positive)) return false;
  if (e1 == 0.f && !detail::zero_edge_inside(cx, cy, ax, ay, positive)) return false;
  if (e2 == 0.f && !detail::zero_edge_inside(ax, ay, bx, by, positive)) return false;
  const float az = r.sz * A[r.kz], bz = r.sz * B[r.kz], cz = r.sz * C[r.kz];
  const double det = double(e0) + double(e1) + double(e2);
  const double t = (double(e0) * az + double(e1) * bz + double(e2) * cz) / det;
  if (!(t >= double(r.t_min))) return false;
  t_out = float(t);
  return true;
}

}  // namespace rvx
