// Classification tables: separate colour/opacity curves, window/level, greyscale ramp, presets.
#include <gtest/gtest.h>

#include "scene/classification.h"

namespace rvx {
namespace {

TEST(Classification, SeparateCurvesMergeExactly) {
  const std::vector<ColorPoint> color = {{100.0, {1.f, 0.8f, 0.6f}}, {0.0, {0.f, 0.f, 0.f}}};  // unsorted
  const std::vector<OpacityPoint> opacity = {{20.0, 0.f}, {60.0, 0.5f}, {200.0, 0.5f}};
  const TransferFunction tf = merge_color_opacity(color, opacity, 2.0);
  EXPECT_EQ(tf.opacity_unit_distance_mm, 2.0);
  ASSERT_EQ(tf.points.size(), 5u);  // 0, 20, 60, 100, 200
  EXPECT_TRUE(tf.validate().empty());
  for (double v = -10.0; v <= 220.0; v += 3.7) {
    const double t = std::clamp(v / 100.0, 0.0, 1.0);
    const double a = v <= 20 ? 0.0 : v >= 60 ? 0.5 : 0.5 * (v - 20) / 40;
    const glm::vec4 c = tf.evaluate(v);
    EXPECT_NEAR(c.r, t, 1e-5) << v;
    EXPECT_NEAR(c.g, 0.8 * t, 1e-5) << v;
    EXPECT_NEAR(c.a, a, 1e-5) << v;
  }
}

TEST(Classification, MissingCurveDefaultsToWhiteOrTransparent) {
  const TransferFunction only_opacity = merge_color_opacity({}, {{0.0, 0.f}, {10.0, 1.f}}, 1.0);
  EXPECT_EQ(only_opacity.evaluate(5.0), glm::vec4(1.f, 1.f, 1.f, 0.5f));
  const TransferFunction only_color = merge_color_opacity({{0.0, {1.f, 0.f, 0.f}}}, {}, 1.0);
  EXPECT_EQ(only_color.evaluate(5.0), glm::vec4(1.f, 0.f, 0.f, 0.f));
  EXPECT_TRUE(merge_color_opacity({}, {}, 1.0).points.empty());
}

TEST(Classification, WindowLevelStretchesTheTableRange) {
  TransferFunction tf;
  tf.points = {{0.0, {0.f, 0.f, 0.f, 0.f}}, {50.0, {0.5f, 0.5f, 0.5f, 0.2f}}, {100.0, {1.f, 1.f, 1.f, 0.4f}}};
  const TransferFunction w = apply_window_level(tf, 400.0, 1000.0);
  ASSERT_EQ(w.points.size(), 3u);
  EXPECT_DOUBLE_EQ(w.points[0].value, 800.0);
  EXPECT_DOUBLE_EQ(w.points[1].value, 1000.0);
  EXPECT_DOUBLE_EQ(w.points[2].value, 1200.0);
  EXPECT_EQ(w.points[1].rgba, tf.points[1].rgba);
  const TransferFunction level_only = apply_window_level(tf, std::nullopt, 10.0);  // keeps width 100
  EXPECT_DOUBLE_EQ(level_only.points[0].value, -40.0);
  EXPECT_DOUBLE_EQ(level_only.points[2].value, 60.0);
  const TransferFunction width_only = apply_window_level(tf, 50.0, std::nullopt);  // keeps centre 50
  EXPECT_DOUBLE_EQ(width_only.points[0].value, 25.0);
  EXPECT_DOUBLE_EQ(width_only.points[2].value, 75.0);
}

TEST(Classification, GreyscaleRamp) {
  const TransferFunction tf = greyscale_ramp(200.0, 40.0);
  EXPECT_EQ(tf.evaluate(-60.0), glm::vec4(0.f));
  EXPECT_EQ(tf.evaluate(-1000.0), glm::vec4(0.f));
  EXPECT_EQ(tf.evaluate(140.0), glm::vec4(1.f));
  const glm::vec4 mid = tf.evaluate(40.0);
  EXPECT_NEAR(mid.r, 0.5f, 1e-6);
  EXPECT_NEAR(mid.a, 0.5f, 1e-6);
}

TEST(Classification, PresetsInHounsfieldUnits) {
  for (const auto& name : preset_names()) {
    auto tf = preset_transfer_function(name, 0.0, 200.0);
    ASSERT_TRUE(tf) << name;
    EXPECT_TRUE(tf->validate().empty()) << name;
  }
  EXPECT_GE(preset_names().size(), 6u);
  const auto bone = *preset_transfer_function("ct-bone", -1024, 3000);
  EXPECT_EQ(bone.evaluate(-1000.0).a, 0.f);  // air
  EXPECT_EQ(bone.evaluate(40.0).a, 0.f);     // soft tissue
  EXPECT_GT(bone.evaluate(1200.0).a, 0.5f);  // cortical bone
  const auto soft = *preset_transfer_function("ct-soft-tissue", -1024, 3000);
  EXPECT_EQ(soft.evaluate(-1000.0).a, 0.f);
  EXPECT_GT(soft.evaluate(40.0).a, 0.f);
  const auto skin = *preset_transfer_function("ct-skin", -1024, 3000);
  EXPECT_EQ(skin.evaluate(-900.0).a, 0.f);
  EXPECT_GT(skin.evaluate(0.0).a, 0.8f);
  // The same table whatever the CT's range: HU are absolute.
  EXPECT_EQ(preset_transfer_function("ct-bone", -2000, 100)->points[1].value, bone.points[1].value);
  EXPECT_FALSE(preset_transfer_function("ct-nothing", 0, 1));
}

TEST(Classification, MrPresetFollowsTheVolumeRange) {
  const auto a = *preset_transfer_function("mr-brain", 0.0, 100.0);
  const auto b = *preset_transfer_function("mr-brain", 0.0, 1000.0);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_NEAR(b.points[i].value, 10.0 * a.points[i].value, 1e-9);
    EXPECT_EQ(a.points[i].rgba, b.points[i].rgba);
  }
  EXPECT_EQ(a.evaluate(10.0).a, 0.f);  // CSF / background
  EXPECT_GT(a.evaluate(85.0).a, 0.f);  // white matter
}

}  // namespace
}  // namespace rvx
