#include "bench/closed_mesh_rays.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <random>

#include "render/surface/ray_tester.h"

namespace rvx {
namespace {

struct Sphere {
  glm::dvec3 center;
  double radius;
};

Sphere bounding_sphere(const TriangleMesh& mesh) {
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const auto& v : mesh.world_vertices()) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  return {0.5 * (lo + hi), std::max(0.5 * glm::length(hi - lo), 1e-6)};
}

glm::dvec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  glm::dvec3 d;
  do d = {n(rng), n(rng), n(rng)};
  while (glm::length(d) < 1e-9);
  return glm::normalize(d);
}

FloatRay ray_at(const glm::dvec3& target, const glm::dvec3& dir, double back) {
  return {glm::vec3(target - back * dir), glm::vec3(dir), 0.f};
}

}  // namespace

TriangleMesh make_grid_cube(int n) {
  TriangleMesh m;
  m.name = "grid cube";
  // Vertices shared between faces: index them by integer position.
  std::vector<int> index(std::size_t(n + 1) * (n + 1) * (n + 1), -1);
  auto vertex = [&](int x, int y, int z) {
    int& id = index[(std::size_t(z) * (n + 1) + y) * (n + 1) + x];
    if (id < 0) {
      id = int(m.vertices.size());
      m.vertices.push_back(glm::vec3(float(x), float(y), float(z)));
    }
    return unsigned(id);
  };
  // Face of the cube normal to `axis` at `side` (0 or n), outward winding.
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side <= n; side += n) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          auto at = [&](int a, int b) {
            int p[3];
            p[axis] = side;
            p[u] = a;
            p[v] = b;
            return vertex(p[0], p[1], p[2]);
          };
          unsigned q[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
          if (side == 0) std::swap(q[1], q[3]);
          // Alternate the diagonal so both diagonal directions occur.
          if ((i + j) % 2 == 0) {
            m.triangles.push_back({q[0], q[1], q[2]});
            m.triangles.push_back({q[0], q[2], q[3]});
          } else {
            m.triangles.push_back({q[0], q[1], q[3]});
            m.triangles.push_back({q[1], q[2], q[3]});
          }
        }
      if (n == 0) break;
    }
  return m;
}

std::vector<FloatRay> random_rays_through(const TriangleMesh& mesh, int count, std::uint32_t seed) {
  const Sphere s = bounding_sphere(mesh);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<FloatRay> rays;
  rays.reserve(std::size_t(count));
  for (int i = 0; i < count; ++i) {
    const glm::dvec3 target = s.center + s.radius * std::cbrt(u(rng)) * random_unit(rng);
    const glm::dvec3 origin = s.center + 3.0 * s.radius * random_unit(rng);
    rays.push_back({glm::vec3(origin), glm::vec3(glm::normalize(target - origin)), 0.f});
  }
  return rays;
}

std::vector<FloatRay> rays_at_shared_features(const TriangleMesh& mesh, std::uint32_t seed) {
  const Sphere s = bounding_sphere(mesh);
  const std::vector<glm::dvec3> world = mesh.world_vertices();
  std::mt19937 rng(seed);
  std::vector<FloatRay> rays;
  for (const auto& v : world) rays.push_back(ray_at(glm::dvec3(glm::vec3(v)), random_unit(rng), 3.0 * s.radius));
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) {
      const unsigned a = t[e], b = t[(e + 1) % 3];
      if (a > b) continue;  // each shared edge once
      const glm::dvec3 mid = 0.5 * (world[a] + world[b]);
      rays.push_back(ray_at(mid, random_unit(rng), 3.0 * s.radius));
    }
  return rays;
}

std::vector<FloatRay> axis_rays_through_grid_cube(int n) {
  std::vector<FloatRay> rays;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) {
        glm::vec3 o(0.f), d(0.f);
        o[axis] = -1.f;
        o[u] = float(i);
        o[v] = float(j);
        d[axis] = 1.f;
        rays.push_back({o, d, 0.f});
      }
  }
  return rays;
}

OddRayCount count_odd_rays(const PreparedFaces& faces, const std::vector<FloatRay>& rays,
                           IntersectTest test) {
  auto count = [&](auto tag) {
    constexpr IntersectTest T = decltype(tag)::value;
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, rays.size(), 64), OddRayCount{},
        [&](const tbb::blocked_range<std::size_t>& r, OddRayCount acc) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const RayTester<T> tester(rays[i]);
            std::uint64_t hits = 0;
            for (std::uint32_t f = 0; f < faces.size(); ++f) {
              float t;
              hits += tester.hit(faces, f, t) ? 1 : 0;
            }
            ++acc.rays;
            acc.hits += hits;
            acc.odd += hits & 1;
          }
          return acc;
        },
        [](OddRayCount a, const OddRayCount& b) {
          a.rays += b.rays;
          a.odd += b.odd;
          a.hits += b.hits;
          return a;
        });
  };
  if (test == IntersectTest::watertight)
    return count(std::integral_constant<IntersectTest, IntersectTest::watertight>{});
  return count(std::integral_constant<IntersectTest, IntersectTest::badouel>{});
}

}  // namespace rvx
