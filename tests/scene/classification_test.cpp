#include <gtest/gtest.h>

#include <cmath>

#include "scene/classification.h"

namespace rvx {
namespace {

TEST(TransferFunction, LinearBetweenPointsClampedOutside) {
  TransferFunction tf;
  tf.points = {{0.0, {0.f, 0.f, 0.f, 0.f}}, {100.0, {1.f, 0.5f, 0.25f, 0.8f}}};
  const glm::vec4 mid = tf.evaluate(25.0);
  EXPECT_FLOAT_EQ(mid.r, 0.25f);
  EXPECT_FLOAT_EQ(mid.g, 0.125f);
  EXPECT_FLOAT_EQ(mid.a, 0.2f);
  EXPECT_FLOAT_EQ(tf.evaluate(-50.0).a, 0.f);
  EXPECT_FLOAT_EQ(tf.evaluate(500.0).a, 0.8f);
}

TEST(TransferFunction, ValidateCatchesErrors) {
  TransferFunction tf;
  EXPECT_NE(tf.validate(), "");
  tf.points = {{10.0, {0.f, 0.f, 0.f, 0.f}}, {5.0, {1.f, 1.f, 1.f, 1.f}}};
  EXPECT_NE(tf.validate().find("sorted"), std::string::npos);
  tf.points = {{0.0, {0.f, 0.f, 0.f, 1.5f}}};
  EXPECT_NE(tf.validate().find("outside"), std::string::npos);
  tf.points = {{0.0, {0.f, 0.f, 0.f, 0.5f}}};
  tf.opacity_unit_distance_mm = 0.0;
  EXPECT_NE(tf.validate(), "");
}

TEST(TransferFunction, DefaultForCtIsValid) {
  EXPECT_EQ(default_transfer_function(-1024.0, 3000.0, "CT").validate(), "");
  EXPECT_EQ(default_transfer_function(0.0, 255.0, "MR").validate(), "");
}

}  // namespace
}  // namespace rvx
