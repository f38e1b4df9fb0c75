// The renderer against non-finite samples: a NaN voxel (kept by the readers as the file has it)
// or +/-3.4e38 voxels interpolated into inf - inf classify as transparent instead of indexing
// outside the table (the crash in ClassificationLut::index).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "render/caster.h"
#include "render/volume/classification_lut.h"
#include "scene/classification.h"

namespace rvx {
namespace {

TransferFunction ramp() {
  TransferFunction tf;
  tf.points = {{0.0, {0, 0, 0, 0}}, {100.0, {1, 1, 1, 0.5f}}};
  return tf;
}

Scene cube(float centre_value) {
  Scene scene;
  Volume v;
  v.geometry.dims = {16, 16, 16};
  std::vector<float> voxels(16 * 16 * 16, 60.f);
  voxels[v.geometry.linear_index(8, 8, 8)] = centre_value;
  v.voxels = std::move(voxels);
  scene.volume = std::move(v);
  scene.transfer_function = ramp();
  return scene;
}

}  // namespace

TEST(NonFiniteSamples, NanTakesTheTransparentEntry) {
  const ClassificationLut lut(ramp(), 1.0, 256);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(lut.index(nan), 256u);
  EXPECT_EQ(lut.lookup(nan), glm::vec4(0.f));
  EXPECT_EQ(lut.index(std::numeric_limits<float>::infinity()), 255u);
  EXPECT_EQ(lut.index(-std::numeric_limits<float>::infinity()), 0u);
  EXPECT_EQ(lut.index(3.4e38f), 255u);
  // The transparent entry keeps "transparent over a range" answers exact.
  EXPECT_TRUE(lut.transparent(-10.f, -1.f));
  EXPECT_FALSE(lut.transparent(-10.f, 50.f));
#if defined(__SSE2__)
  std::uint32_t idx[4];
  lut.index4(_mm_setr_ps(nan, 50.f, std::numeric_limits<float>::infinity(), -1e30f), idx);
  EXPECT_EQ(idx[0], 256u);
  EXPECT_EQ(idx[1], lut.index(50.f));
  EXPECT_EQ(idx[2], 255u);
  EXPECT_EQ(idx[3], 0u);
#endif
}

TEST(NonFiniteSamples, NanAndHugeVoxelsRenderWithoutCrashing) {
  Camera cam;
  cam.width = cam.height = 48;
  const Scene plain = cube(60.f);
  Image reference;
  ASSERT_TRUE(render(plain, cam, RenderSettings{}, reference).ok());
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(), 3.4e38f, -3.4e38f}) {
    for (const bool ess : {true, false}) {
      Scene scene = cube(bad);
      RenderSettings s;
      s.empty_space_skipping = ess;
      Image image;
      ASSERT_TRUE(render(scene, cam, s, image).ok());
      ASSERT_EQ(image.pixels.size(), reference.pixels.size());
      // Every pixel finite; rays that miss the bad voxel's neighbourhood are unchanged.
      std::size_t same = 0;
      for (std::size_t i = 0; i < image.pixels.size(); ++i) {
        for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(image.pixels[i][c])) << "pixel " << i;
        same += image.pixels[i] == reference.pixels[i];
      }
      EXPECT_GT(same, image.pixels.size() * 9 / 10) << bad;
    }
  }
}

}  // namespace rvx
