// ROI rasterisation against voxel counts worked out by hand: contours with vertices between voxel
// centres, holes, contours further apart than the slices, contours between slices, an oblique
// grid, overlapping ROIs.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scene/structure_set.h"

namespace rvx {
namespace {

VolumeGeometry grid(glm::ivec3 dims, glm::dvec3 spacing = {1, 1, 1}, glm::dvec3 origin = {0, 0, 0}) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacing_mm = spacing;
  g.origin_mm = origin;
  return g;
}

std::vector<glm::dvec3> rect(double x0, double y0, double x1, double y1, double z) {
  return {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
}

std::size_t voxels(const std::vector<RoiRun>& runs) {
  std::size_t n = 0;
  for (const auto& r : runs) n += std::size_t(r.i1 - r.i0);
  return n;
}

std::size_t count(const LabelVolume& lv, Label l) { return std::size_t(std::count(lv.labels.begin(), lv.labels.end(), l)); }

TEST(RoiRaster, RectangleBetweenVoxelCentresOnThreeSlices) {
  Roi roi;
  roi.name = "box";
  // Centres 3..7 in x (5), 4..9 in y (6), on slices 2, 3, 4.
  for (double z : {2.0, 3.0, 4.0}) roi.contours.push_back(rect(2.5, 3.5, 7.5, 9.5, z));
  auto runs = rasterize_roi(roi, grid({12, 12, 8}));
  ASSERT_TRUE(runs) << runs.error();
  EXPECT_EQ(voxels(*runs), 3u * 5u * 6u);
  for (const auto& r : *runs) {
    EXPECT_GE(r.k, 2);
    EXPECT_LE(r.k, 4);
    EXPECT_EQ(r.i0, 3);
    EXPECT_EQ(r.i1, 8);
  }
}

TEST(RoiRaster, ContourInsideAnotherIsAHole) {
  Roi roi;
  roi.contours = {rect(0.5, 0.5, 10.5, 10.5, 0.0), rect(3.5, 3.5, 6.5, 6.5, 0.0)};
  auto runs = rasterize_roi(roi, grid({12, 12, 1}));
  ASSERT_TRUE(runs);
  EXPECT_EQ(voxels(*runs), 100u - 9u);
}

TEST(RoiRaster, SparseContoursFillHalfTheirSpacingAndContoursBetweenSlicesGoToTheNearest) {
  Roi sparse;
  for (double z : {3.0, 6.0, 9.0}) sparse.contours.push_back(rect(0.5, 0.5, 2.5, 2.5, z));  // 4 voxels a slice
  auto runs = rasterize_roi(sparse, grid({4, 4, 14}));
  ASSERT_TRUE(runs);
  // Planes 3 apart reach 1.5 slices: slices 2..10.
  EXPECT_EQ(voxels(*runs), 9u * 4u);
  Roi between;
  between.contours.push_back(rect(0.5, 0.5, 2.5, 2.5, 4.4));
  runs = rasterize_roi(between, grid({4, 4, 8}));
  ASSERT_TRUE(runs);
  ASSERT_EQ(voxels(*runs), 4u);
  EXPECT_EQ((*runs)[0].k, 4);
}

TEST(RoiRaster, TriangleAreaAndObliqueGrid) {
  // Shoelace area of the triangle; the centre count differs by at most about half the perimeter.
  const glm::dvec2 a(10.2, 10.3), b(80.7, 15.1), c(30.4, 70.9);
  const double area = 0.5 * std::abs((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y));
  const double perimeter = glm::length(b - a) + glm::length(c - b) + glm::length(a - c);
  Roi tri;
  tri.contours.push_back({{a, 0.0}, {b, 0.0}, {c, 0.0}});
  auto runs = rasterize_roi(tri, grid({100, 100, 1}));
  ASSERT_TRUE(runs);
  EXPECT_NEAR(double(voxels(*runs)), area, 0.5 * perimeter);
  // The same square seen by a grid turned 30 degrees about z: the contour turned with it gives
  // the same voxels.
  VolumeGeometry g = grid({20, 20, 3}, {0.8, 0.8, 2.0}, {5, -3, 10});
  const double t = 30 * std::numbers::pi / 180;
  g.direction = glm::dmat3(std::cos(t), std::sin(t), 0, -std::sin(t), std::cos(t), 0, 0, 0, 1);
  Roi turned;
  std::vector<glm::dvec3> square;
  for (glm::dvec2 ij : {glm::dvec2(2.5, 3.5), glm::dvec2(9.5, 3.5), glm::dvec2(9.5, 12.5), glm::dvec2(2.5, 12.5)})
    square.push_back(g.index_to_world({ij, 1.0}));
  turned.contours.push_back(square);
  runs = rasterize_roi(turned, g);
  ASSERT_TRUE(runs) << runs.error();
  EXPECT_EQ(voxels(*runs), 7u * 9u);
}

TEST(RoiRaster, ContourAcrossSlicesIsRefusedByName) {
  Roi roi;
  roi.name = "Tilted";
  roi.contours.push_back({{0, 0, 0}, {5, 0, 0}, {5, 5, 3}});
  auto runs = rasterize_roi(roi, grid({8, 8, 8}));
  ASSERT_FALSE(runs);
  EXPECT_NE(runs.error().find("ROI 'Tilted' contour 1"), std::string::npos) << runs.error();
  Roi two;
  two.name = "Line";
  two.contours.push_back({{0, 0, 0}, {5, 0, 0}});
  EXPECT_FALSE(rasterize_roi(two, grid({8, 8, 8})));
}

TEST(RoiRaster, SmallerRoiWinsWhereRoisOverlap) {
  Roi small, big;
  small.name = "PTV";
  small.interpreted_type = "PTV";
  small.color = {1, 0, 0};
  small.contours.push_back(rect(4.5, 4.5, 8.5, 8.5, 1.0));  // 16 voxels
  big.name = "Brain";
  big.interpreted_type = "ORGAN";
  big.contours.push_back(rect(0.5, 0.5, 12.5, 12.5, 1.0));  // 144 voxels
  for (const auto& order : {std::vector<Roi>{small, big}, std::vector<Roi>{big, small}}) {
    auto lv = rasterize_rois(order, grid({14, 14, 3}));
    ASSERT_TRUE(lv) << lv.error();
    const Label ptv = order[0].name == "PTV" ? 1 : 2, brain = 3 - ptv;
    EXPECT_EQ(count(*lv, ptv), 16u);
    EXPECT_EQ(count(*lv, brain), 144u - 16u);
    EXPECT_EQ(lv->validate(), "");
    ASSERT_NE(lv->table.find(0), nullptr);
    EXPECT_TRUE(lv->table.find(0)->use_scene_table);  // the CT as usual outside the ROIs
    EXPECT_EQ(lv->table.find(ptv)->name, "PTV");
    EXPECT_GT(lv->table.find(ptv)->rgba.a, lv->table.find(brain)->rgba.a);  // target opaque, organ see-through
  }
}

}  // namespace
}  // namespace rvx
