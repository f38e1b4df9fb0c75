// Phong shading: volume normals from central differences of the field, meshes from face normals.
#include <gtest/gtest.h>

#include <cmath>

#include "render/volume/compositor.h"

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

}  // namespace
}  // namespace rvx
