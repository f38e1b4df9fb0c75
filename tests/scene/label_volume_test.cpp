// Label volumes: table lookups and checks, and resampling onto another grid by world position.
#include <gtest/gtest.h>

#include "scene/label_volume.h"

namespace rvx {
namespace {

TEST(LabelTable, FindAndValidate) {
  LabelTable t;
  t.labels = {{3, "a", {1.f, 0.f, 0.f, 0.5f}, true, std::nullopt, false},
              {9, "b", {0.f, 1.f, 0.f, 0.5f}, false, std::nullopt, false}};
  EXPECT_TRUE(t.validate().empty());
  ASSERT_NE(t.find(9), nullptr);
  EXPECT_EQ(t.find(9)->name, "b");
  EXPECT_EQ(t.find(4), nullptr);
  t.labels.push_back(t.labels[0]);
  EXPECT_NE(t.validate().find("listed twice"), std::string::npos);
  t.labels.pop_back();
  t.labels[0].rgba.a = 1.5f;
  EXPECT_NE(t.validate().find("outside 0..1"), std::string::npos);
}

TEST(LabelTable, DefaultTableShowsEveryNonZeroLabelInDistinctColours) {
  const LabelTable t = default_label_table({0, 1, 2, 5});
  ASSERT_EQ(t.labels.size(), 3u);
  EXPECT_EQ(t.find(0), nullptr);
  EXPECT_NE(glm::vec3(t.find(1)->rgba), glm::vec3(t.find(2)->rgba));
  EXPECT_TRUE(t.find(5)->visible);
}

TEST(LabelVolume, ResampleByWorldCoordinates) {
  // Source: 2 mm voxels, x axis flipped (direction -1), origin at x = +9: voxel i sits at
  // x = 9 - 2i. Label = i + 1.
  LabelVolume src;
  src.geometry.dims = {10, 2, 2};
  src.geometry.spacing_mm = {2.0, 1.0, 1.0};
  src.geometry.origin_mm = {9.0, 0.0, 0.0};
  src.geometry.direction = glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1));
  src.labels.resize(src.geometry.voxel_count());
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 10; ++i) src.labels[src.geometry.linear_index(i, j, k)] = Label(i + 1);
  ASSERT_TRUE(src.validate().empty());
  // Target: 1 mm voxels from x = -14 (outside the source's [-10, 10] box) to x = 9.
  VolumeGeometry dst;
  dst.dims = {24, 2, 2};
  dst.origin_mm = {-14.0, 0.0, 0.0};
  const LabelVolume out = resample_labels(src, dst);
  ASSERT_EQ(out.labels.size(), dst.voxel_count());
  for (int i = 0; i < 24; ++i) {
    const double x = -14.0 + i;
    const double si = (9.0 - x) / 2.0;  // source index of that world x
    const int nearest = int(std::floor(si + 0.5));
    const Label want = nearest >= 0 && nearest < 10 ? Label(nearest + 1) : 0;
    EXPECT_EQ(out.at(i, 1, 1), want) << "x " << x;
  }
  EXPECT_FALSE(same_grid(src.geometry, dst));
  EXPECT_TRUE(same_grid(dst, dst));
  EXPECT_EQ(resample_labels(out, dst).labels, out.labels);
}

}  // namespace
}  // namespace rvx
