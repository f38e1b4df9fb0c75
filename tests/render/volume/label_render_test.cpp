// Segmentation-based rendering: per-label colours, own tables, hidden labels, and boundaries
// from interpolated per-label masks (continuous across a voxel, no staircase).
#include <gtest/gtest.h>

#include <cmath>

#include "render/caster.h"
#include "render/volume/label_classifier.h"
#include "render/test_scenes.h"

namespace rvx {
namespace {

// A 4x2x2 grid: voxels x < 2 carry label 1, x >= 2 label `right`.
struct TwoLabels {
  LabelTable table;
  std::vector<Label> labels;
  CellLocator cells{glm::ivec3(4, 2, 2)};
  TwoLabels(Label right) {
    labels.resize(16);
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i) labels[std::size_t((k * 2 + j) * 4 + i)] = i < 2 ? 1 : right;
  }
};

TEST(LabelClassifier, BoundaryBlendsMasksLinearlyAcrossTheVoxel) {
  TwoLabels g(0);
  g.table.labels = {{1, "one", {1.f, 0.f, 0.f, 0.4f}, true, std::nullopt, false}};
  const ClassificationLut scene_lut;
  const LabelClassification lc = make_label_classification(g.table, scene_lut, 0.5);
  const LabelLookup lookup{g.labels.data(), lc.classes.data(), std::uint32_t(lc.classes.size())};
  const float step_alpha = float(1.0 - std::pow(1.0 - 0.4, 0.5));  // per 0.5 mm step
  for (float f : {0.f, 0.1f, 0.25f, 0.5f, 0.8f, 1.f}) {
    const SampleCell cell = g.cells.locate({1.f + f, 0.3f, 0.6f});
    const glm::vec4 c = lookup.classify(g.cells, cell, 0.f);
    // Label 1's mask falls from 1 at voxel 1 to 0 at voxel 2; label 0 is not in the table (hidden).
    EXPECT_NEAR(c.a, (1.f - f) * step_alpha, 1e-6) << f;
    if (c.a > 0.f) {
      EXPECT_NEAR(c.r, 1.f, 1e-6);
    }
  }
  // Inside the label: its colour unchanged.
  const glm::vec4 inside = lookup.classify(g.cells, g.cells.locate({0.5f, 0.5f, 0.5f}), 0.f);
  EXPECT_NEAR(inside.a, step_alpha, 1e-7);
}

TEST(LabelClassifier, TwoVisibleLabelsBlendColoursByOpacityWeight) {
  TwoLabels g(2);
  g.table.labels = {{1, "red", {1.f, 0.f, 0.f, 0.2f}, true, std::nullopt, false},
                    {2, "blue", {0.f, 0.f, 1.f, 0.6f}, true, std::nullopt, false}};
  const ClassificationLut scene_lut;
  const LabelClassification lc = make_label_classification(g.table, scene_lut, 1.0);
  const LabelLookup lookup{g.labels.data(), lc.classes.data(), std::uint32_t(lc.classes.size())};
  const glm::vec4 c = lookup.classify(g.cells, g.cells.locate({1.25f, 0.f, 0.f}), 0.f);
  const float a = 0.75f * 0.2f + 0.25f * 0.6f;
  EXPECT_NEAR(c.a, a, 1e-6);
  EXPECT_NEAR(c.r, 0.75f * 0.2f / a, 1e-6);
  EXPECT_NEAR(c.b, 0.25f * 0.6f / a, 1e-6);
}

TEST(LabelClassifier, OwnTableClassifiesTheIntensityInsideTheLabel) {
  TwoLabels g(0);
  LabelInfo l{1, "ramp", {}, true, TransferFunction{}, false};
  l.transfer_function->points = {{0.0, {0.f, 1.f, 0.f, 0.f}}, {100.0, {0.f, 1.f, 0.f, 0.5f}}};
  g.table.labels = {l};
  const ClassificationLut scene_lut;
  const LabelClassification lc = make_label_classification(g.table, scene_lut, 1.0);
  const LabelLookup lookup{g.labels.data(), lc.classes.data(), std::uint32_t(lc.classes.size())};
  const glm::vec4 c = lookup.classify(g.cells, g.cells.locate({0.5f, 0.5f, 0.5f}), 50.f);
  EXPECT_NEAR(c.a, 0.25f, 2e-3);  // table value at 50, within one of 4096 entries
  EXPECT_NEAR(c.g, 1.f, 1e-6);
  // Hidden label: transparent whatever its table says.
  g.table.labels[0].visible = false;
  const LabelClassification hidden = make_label_classification(g.table, scene_lut, 1.0);
  const LabelLookup hl{g.labels.data(), hidden.classes.data(), std::uint32_t(hidden.classes.size())};
  EXPECT_EQ(hl.classify(g.cells, g.cells.locate({0.5f, 0.5f, 0.5f}), 50.f).a, 0.f);
}

// A labelled ball rendered through the caster: opacity along the centre chord is that of a
// homogeneous ball of the label's opacity, and hiding the label empties the image.
TEST(LabelRendering, VisibleLabelHasItsOpacityHiddenLabelIsTransparent) {
  Scene scene;
  scene.volume = testing::field_volume(40, [](const glm::dvec3&) { return 0.f; });
  scene.transfer_function = testing::inside_table(0.9f);  // would be nearly opaque everywhere
  LabelVolume lv;
  lv.geometry = scene.volume->geometry;
  lv.labels.resize(lv.geometry.voxel_count());
  const double R = 12.0;
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i)
        lv.labels[lv.geometry.linear_index(i, j, k)] =
            glm::length(lv.geometry.index_to_world({double(i), double(j), double(k)})) < R ? 7 : 0;
  lv.table.labels = {{7, "ball", {0.2f, 0.9f, 0.3f, 0.1f}, true, std::nullopt, false}};
  scene.labels = lv;
  Camera cam;
  cam.width = cam.height = 41;
  RenderSettings rs;
  rs.ert_threshold = 1.0;
  Image img;
  ASSERT_TRUE(render(scene, cam, rs, img).ok());
  // The centre pixel's ray passes through the ball's centre: chord 2R, give or take the half
  // voxel over which the mask blends (the 0.5 level sits on the voxelised ball's surface).
  const glm::vec4 c = img.at(20, 20);
  EXPECT_NEAR(c.a, testing::path_opacity(0.1, 2 * R), 0.03);
  EXPECT_NEAR(c.g / c.a, 0.9f, 1e-4);
  EXPECT_EQ(img.at(1, 1).a, 0.f);  // outside the ball: label 0 not in the table

  scene.labels->table.labels[0].visible = false;
  ASSERT_TRUE(render(scene, cam, rs, img).ok());
  for (const auto& p : img.pixels) ASSERT_EQ(p.a, 0.f);

  // "tf": "scene" uses the intensity table inside the label.
  scene.labels->table.labels[0] = {7, "ball", {}, true, std::nullopt, true};
  ASSERT_TRUE(render(scene, cam, rs, img).ok());
  EXPECT_GT(img.at(20, 20).a, 0.99f);
  EXPECT_EQ(img.at(1, 1).a, 0.f);
}

}  // namespace
}  // namespace rvx
