#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/volume.h"

namespace rvx {
namespace {

VolumeGeometry oblique_geometry() {
  VolumeGeometry g;
  g.dims = {4, 5, 6};
  g.spacing_mm = {0.5, 0.8, 2.5};
  g.origin_mm = {-10.0, 20.0, 35.0};
  // Rotation of 30 degrees about z, then 20 about x: the columns are the axis directions.
  const glm::dmat4 r = glm::rotate(glm::dmat4(1.0), glm::radians(20.0), glm::dvec3(1, 0, 0)) *
                       glm::rotate(glm::dmat4(1.0), glm::radians(30.0), glm::dvec3(0, 0, 1));
  g.direction = glm::dmat3(r);
  return g;
}

TEST(VolumeGeometry, IndexToWorldFollowsDicomConvention) {
  const VolumeGeometry g = oblique_geometry();
  const glm::dvec3 ijk(1.0, 2.0, 3.0);
  // Hand-expanded: origin + i*sx*col0 + j*sy*col1 + k*sz*col2.
  const glm::dvec3 expected = g.origin_mm + 1.0 * 0.5 * g.direction[0] + 2.0 * 0.8 * g.direction[1] +
                              3.0 * 2.5 * g.direction[2];
  const glm::dvec3 w = g.index_to_world(ijk);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(w[a], expected[a], 1e-12);
  const glm::dvec3 m = glm::dvec3(g.index_to_world_matrix() * glm::dvec4(ijk, 1.0));
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(m[a], expected[a], 1e-12);
}

TEST(VolumeGeometry, WorldToIndexInvertsIndexToWorld) {
  const VolumeGeometry g = oblique_geometry();
  for (const glm::dvec3 ijk : {glm::dvec3(0, 0, 0), glm::dvec3(3, 4, 5), glm::dvec3(-0.5, 2.25, 4.75)}) {
    const glm::dvec3 back = g.world_to_index(g.index_to_world(ijk));
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(back[a], ijk[a], 1e-12);
    const glm::dvec3 back_m =
        glm::dvec3(g.world_to_index_matrix() * glm::dvec4(g.index_to_world(ijk), 1.0));
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(back_m[a], ijk[a], 1e-12);
  }
}

TEST(VolumeGeometry, AxisStepsHaveSpacingLength) {
  const VolumeGeometry g = oblique_geometry();
  const glm::dvec3 o = g.index_to_world({0, 0, 0});
  EXPECT_NEAR(glm::length(g.index_to_world({1, 0, 0}) - o), 0.5, 1e-12);
  EXPECT_NEAR(glm::length(g.index_to_world({0, 1, 0}) - o), 0.8, 1e-12);
  EXPECT_NEAR(glm::length(g.index_to_world({0, 0, 1}) - o), 2.5, 1e-12);
}

TEST(VolumeGeometry, CornersCoverHalfVoxelBeyondCentres) {
  VolumeGeometry g;
  g.dims = {10, 20, 30};
  g.spacing_mm = {1.0, 2.0, 3.0};
  g.origin_mm = {5.0, 6.0, 7.0};
  const auto c = g.world_corners();
  EXPECT_DOUBLE_EQ(c[0].x, 4.5);
  EXPECT_DOUBLE_EQ(c[0].y, 5.0);
  EXPECT_DOUBLE_EQ(c[0].z, 5.5);
  EXPECT_DOUBLE_EQ(c[7].x, 5.0 + 9.5);
  EXPECT_DOUBLE_EQ(c[7].y, 6.0 + 19.5 * 2.0);
  EXPECT_DOUBLE_EQ(c[7].z, 7.0 + 29.5 * 3.0);
}

TEST(VolumeGeometry, ValidateRejectsBadGeometry) {
  VolumeGeometry g;
  EXPECT_NE(g.validate().find("zero size"), std::string::npos);
  g.dims = {2, 2, 2};
  EXPECT_EQ(g.validate(), "");
  g.spacing_mm.y = 0.0;
  EXPECT_NE(g.validate().find("spacing"), std::string::npos);
  g.spacing_mm.y = 1.0;
  g.direction[2] = glm::dvec3(0.0);
  EXPECT_NE(g.validate().find("singular"), std::string::npos);
}

TEST(Volume, ValueRangeAndTypes) {
  Volume v;
  v.geometry.dims = {2, 1, 1};
  v.voxels = std::vector<std::int16_t>{-1000, 1200};
  EXPECT_EQ(v.value_range(), (std::pair<double, double>(-1000.0, 1200.0)));
  EXPECT_STREQ(v.datatype_name(), "int16");
  EXPECT_EQ(v.voxel_bytes(), 4u);
  EXPECT_DOUBLE_EQ(v.value(1, 0, 0), 1200.0);
}

// The range of every integer type against a plain fold, at sizes around the block length of the
// vectorised scan and with the extremes placed in the whole blocks and in the tail.
template <class T>
void expect_range_is_the_fold(std::size_t n, std::uint32_t seed) {
  std::vector<T> values(n);
  std::uint32_t x = seed;
  for (auto& e : values) {
    x = x * 1664525u + 1013904223u;
    e = T(x >> 9);
  }
  if (n > 3) {
    values[n / 3] = std::numeric_limits<T>::lowest();  // in a whole block
    values[n - 1] = std::numeric_limits<T>::max();     // in the tail for most sizes
  }
  Volume v;
  v.geometry.dims = {int(n), 1, 1};
  v.voxels = values;
  double lo = double(values[0]), hi = lo;
  for (const T e : values) lo = std::min(lo, double(e)), hi = std::max(hi, double(e));
  EXPECT_EQ(v.value_range(), (std::pair<double, double>(lo, hi))) << n;
}

TEST(Volume, ValueRangeIsThePlainFoldForEveryIntegerType) {
  for (std::size_t n : {1u, 2u, 63u, 64u, 65u, 127u, 128u, 1000u, 4099u}) {
    expect_range_is_the_fold<std::uint8_t>(n, 1);
    expect_range_is_the_fold<std::int16_t>(n, 2);
    expect_range_is_the_fold<std::uint16_t>(n, 3);
  }
}

// The boundaries of each integer type, values kept exactly; anything not whole, out of range or
// NaN leaves the float storage alone.
TEST(Volume, SmallestExactTypeKeepsEveryValue) {
  auto stored = [](std::vector<float> values) {
    Volume v;
    v.geometry.dims = {int(values.size()), 1, 1};
    v.voxels = values;
    const bool changed = store_in_smallest_exact_type(v);
    for (std::size_t i = 0; i < values.size(); ++i) EXPECT_EQ(v.value(int(i), 0, 0), double(values[i])) << i;
    EXPECT_EQ(changed, v.voxels.index() != 3);
    return std::string(v.datatype_name());
  };
  EXPECT_EQ(stored({0.f, 255.f, -0.f}), "uint8");
  EXPECT_EQ(stored({0.f, 256.f}), "int16");
  EXPECT_EQ(stored({-32768.f, 32767.f}), "int16");
  EXPECT_EQ(stored({0.f, 32768.f, 65535.f}), "uint16");
  EXPECT_EQ(stored({-1.f, 32768.f}), "float32");
  EXPECT_EQ(stored({0.f, 65536.f}), "float32");
  EXPECT_EQ(stored({-32769.f, 0.f}), "float32");
  EXPECT_EQ(stored({1.f, 2.5f}), "float32");
  EXPECT_EQ(stored({1.f, 1e-7f}), "float32");
  const float nan = std::nanf("");
  Volume v;
  v.geometry.dims = {2, 1, 1};
  v.voxels = std::vector<float>{1.f, nan};
  EXPECT_FALSE(store_in_smallest_exact_type(v));
  EXPECT_STREQ(v.datatype_name(), "float32");
  v.voxels = std::vector<std::int16_t>{1, 2};  // integer volumes are left as they are
  EXPECT_FALSE(store_in_smallest_exact_type(v));
  EXPECT_STREQ(v.datatype_name(), "int16");
}

}  // namespace
}  // namespace rvx
