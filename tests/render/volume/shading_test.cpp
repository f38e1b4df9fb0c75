// Phong shading: volume normals from central differences of the field, meshes from face normals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "render/volume/compositor.h"
#include "test_support.h"

namespace rvx {
namespace {

TEST(Shading, GradientNormalGivesHeadlightPhong) {
  // Field v = z (index units) on a grid with 2 mm slices: the world gradient is along +z.
  Volume v;
  v.geometry.dims = {6, 6, 6};
  v.geometry.spacing_mm = {1.0, 1.0, 2.0};
  std::vector<float> voxels(216);
  for (int k = 0; k < 6; ++k)
    for (int i = 0; i < 36; ++i) voxels[std::size_t(k * 36 + i)] = float(k);
  v.voxels = voxels;
  const VolumeSampler<float> sampler(v);
  const glm::vec3 g = sampler.gradient({2.5f, 2.5f, 2.5f});
  EXPECT_NEAR(g.x, 0.f, 1e-6);
  EXPECT_NEAR(g.z, 1.f, 1e-6);

  TransferFunction tf;
  tf.points = {{-1.0, {0.5f, 0.5f, 0.5f, 0.2f}}, {10.0, {0.5f, 0.5f, 0.5f, 0.2f}}};
  const ClassificationLut lut(tf, 1.0);
  CompositeParams p;
  p.lut = &lut;
  p.step_mm = 1.f;
  p.ert_threshold = 1.f;
  p.shading = true;
  const glm::dmat3 m(v.geometry.index_to_world_matrix());
  p.gradient_to_world = glm::mat3(glm::transpose(glm::inverse(m)));
  const double theta = 0.6;  // ray tilted from the normal
  VolumeSpan span;
  span.dir_world = glm::vec3(0.f, float(std::sin(theta)), float(std::cos(theta)));
  span.origin_idx = {2.5f, 1.5f, 1.5f};
  span.dir_idx = glm::vec3(0.f, span.dir_world.y, span.dir_world.z / 2.f);
  span.t0 = 0.f;
  span.t1 = 2.f;
  HitList hits;
  CompositeCounters counters;
  const RayAccumulator acc = composite_ray(&sampler, span, hits, p, counters);
  const double d = std::cos(theta);
  const double shaded = 0.5 * (0.3 + 0.7 * d) + 0.25 * std::pow(d, 24.0);
  ASSERT_GT(acc.alpha, 0.f);
  EXPECT_NEAR(acc.color.r / acc.alpha, shaded, 1e-5);
  p.shading = false;
  const RayAccumulator flat = composite_ray(&sampler, span, hits, p, counters);
  EXPECT_NEAR(flat.color.r / flat.alpha, 0.5, 1e-6);
}

TEST(Shading, MeshUsesFaceNormalTwoSided) {
  const glm::vec4 rgba(0.8f, 0.4f, 0.2f, 0.5f);
  const std::uint32_t mesh_of_face = 0;
  const glm::vec3 normal(0.f, 0.f, 1.f);
  CompositeParams p;
  p.mesh_rgba = &rgba;
  p.mesh_of_face = &mesh_of_face;
  p.face_normal = &normal;
  p.shading = true;
  p.ert_threshold = 1.f;
  HitList hits;
  hits.insert({3.f, 0});
  VolumeSpan span;
  span.dir_world = glm::normalize(glm::vec3(0.f, -1.f, -1.f));  // from the back side
  CompositeCounters counters;
  const RayAccumulator acc = composite_ray<float>(nullptr, span, hits, p, counters);
  const float d = std::sqrt(0.5f);
  EXPECT_NEAR(acc.color.r, 0.5f * std::min(1.f, 0.8f * (0.3f + 0.7f * d) + 0.25f * std::pow(d, 24.f)), 1e-6);
  EXPECT_NEAR(acc.color.b, 0.5f * (0.2f * (0.3f + 0.7f * d) + 0.25f * std::pow(d, 24.f)), 1e-6);
  EXPECT_NEAR(acc.alpha, 0.5f, 1e-7);
}

TEST(Shading, WholePowerIsCloseToPow) {
  EXPECT_EQ(whole_power(0.37f, 0), 1.f);
  EXPECT_EQ(whole_power(0.37f, 1), 0.37f);
  EXPECT_EQ(whole_power(0.5f, 24), std::ldexp(1.f, -24));  // powers of two are exact
  EXPECT_EQ(whole_power(1.f, 24), 1.f);
  EXPECT_EQ(whole_power(0.f, 24), 0.f);
  double worst = 0.0;
  for (int i = 300; i <= 10000; ++i) {  // x^24 a normal float from x = 0.03
    const float x = float(i) / 10000.f;
    const double exact = std::pow(double(x), 24.0);
    worst = std::max(worst, std::abs(double(whole_power(x, 24)) - exact) / exact);
  }
  EXPECT_LT(worst, 2e-6);  // a few float ulps: 24 rounded multiplies at most
}

#if defined(__SSE2__)
// The four lanes light each sample with lit_by_gradient's bits: random gradients (some zero, tiny
// or huge, some NaN), colours (some transparent), directions and matrices.
TEST(Shading, PhongLanesAreBitwiseTheScalarLighting) {
  test::XorShift32 rng{0x5eed1234u};
  auto uniform = [&](float lo, float hi) { return lo + (hi - lo) * float(rng() >> 8) / float(1 << 24); };
  auto bits = [](const glm::vec4& c) {
    std::uint32_t b[4];
    std::memcpy(b, &c, sizeof b);
    return std::vector<std::uint32_t>(b, b + 4);
  };
  const PhongParams phong;
  int lit = 0, unlit = 0;
  for (int round = 0; round < 2000; ++round) {
    glm::mat3 m;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r) m[c][r] = uniform(-2.f, 2.f);
    const glm::vec3 dir = glm::normalize(glm::vec3(uniform(-1.f, 1.f), uniform(-1.f, 1.f), uniform(-1.f, 1.f)));
    const PhongLanes lanes(phong, m);
    glm::vec3 g[4];
    glm::vec4 c[4], expected[4];
    for (int l = 0; l < 4; ++l) {
      const int kind = int(rng() % 8);
      const float scale = kind == 0 ? 0.f : kind == 1 ? 1e-7f : kind == 2 ? 1e30f : uniform(0.f, 400.f);
      g[l] = scale * glm::vec3(uniform(-1.f, 1.f), uniform(-1.f, 1.f), uniform(-1.f, 1.f));
      if (kind == 3) g[l].y = std::numeric_limits<float>::quiet_NaN();
      c[l] = glm::vec4(uniform(0.f, 1.f), uniform(0.f, 1.f), uniform(0.f, 1.f), rng() % 4 == 0 ? 0.f : uniform(0.f, 1.f));
      expected[l] = c[l].a > 0.f ? lit_by_gradient(phong, m, dir, g[l], c[l]) : c[l];
      (bits(expected[l]) == bits(c[l]) ? unlit : lit) += 1;
    }
    lanes.light(g, dir, c);
    for (int l = 0; l < 4; ++l) ASSERT_EQ(bits(c[l]), bits(expected[l])) << "round " << round << " lane " << l;
  }
  EXPECT_GT(lit, 3000);
  EXPECT_GT(unlit, 1000);
}
#endif

}  // namespace
}  // namespace rvx
