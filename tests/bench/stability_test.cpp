// The stability report's own parts on its quick cases: every case runs, the counts are what the
// geometry says (Badouel's test doubles or drops hits on the grid cube's shared edges, the
// watertight test does not), and the targets hold.
#include <gtest/gtest.h>

#include <algorithm>

#include "bench/stability.h"

namespace rvx {
namespace {

// One test: each test case is a process of its own under ctest, and the quick run takes seconds.
TEST(Stability, QuickCases) {
  StabilityOptions opt;
  opt.quick = true;
  auto result = run_stability(opt);
  ASSERT_TRUE(result.ok()) << result.error();
  const std::vector<StabilityRow>& rows = *result;

  // Every case runs with every method and test.
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.size() % 6, 0u);  // 2 tests x 3 methods per variant
  for (const char* name : {"grazing", "coincident faces", "intersecting meshes", "surface on voxel plane",
                           "camera inside", "slivers", "far from origin", "steps", "ERT near 1", "non-finite voxels"})
    EXPECT_TRUE(std::any_of(rows.begin(), rows.end(), [&](const StabilityRow& r) { return r.case_name == name; }))
        << name;

  // The counts are what the geometry says. Rays exactly through the grid cube's shared edges
  // and vertices (the first case): the watertight test matches its own reference everywhere;
  // Badouel's counts a crossing twice (or not at all) at shared edges, so its pixels differ.
  const StabilityRow& badouel = rows[0];
  const StabilityRow& watertight = rows[3];
  ASSERT_EQ(badouel.case_name, "grazing");
  ASSERT_EQ(badouel.test, IntersectTest::badouel);
  ASSERT_EQ(watertight.test, IntersectTest::watertight);
  EXPECT_EQ(watertight.rays, 81u);  // the 9 x 9 integer points of the cube's projection
  EXPECT_EQ(watertight.off_pixels, 0u);
  EXPECT_GT(badouel.off_pixels, 0u);

  // The targets: a ray from outside a closed mesh and leaving it crosses it an even number of
  // times (watertight test); no NaN/Inf pixel; methods and thread counts bitwise identical.
  for (const auto& r : rows) {
    const std::string where = r.case_name + ": " + r.variant + " " + to_string(r.test) + " " + to_string(r.method);
    if (r.test == IntersectTest::watertight) {
      EXPECT_EQ(r.odd_rays, 0u) << where;
    }
    EXPECT_EQ(r.nonfinite_pixels, 0u) << where;
    EXPECT_EQ(r.differ_from_brute, 0u) << where;
    EXPECT_EQ(r.differ_across_threads, 0u) << where;
  }
  for (const auto& line : stability_verdict(rows)) EXPECT_NE(line.find(": met"), std::string::npos) << line;

  const std::string table = stability_table(rows), json = stability_json(rows);
  EXPECT_NE(table.find("slivers"), std::string::npos);
  EXPECT_NE(json.find("\"odd_parity_rays\""), std::string::npos);
  EXPECT_NE(json.find("\"targets\""), std::string::npos);
}

// Far from the origin at extreme zoom at the full report's size (128 px, zoom up to 1e4 around
// -700 mm): the rectangles' margin covers the float rays' reach, so rects and grid find every
// hit brute force finds (a 0.01 px margin dropped hits there: 3 odd-parity rays with the
// watertight test, 3 pixels off brute force).
TEST(Stability, FarFromOriginAtExtremeZoomMethodsAgree) {
  StabilityOptions opt;
  opt.only_case = "far from origin";
  auto result = run_stability(opt);
  ASSERT_TRUE(result.ok()) << result.error();
  ASSERT_GE(result->size(), 6u * 5u);  // 5 variants x 2 tests x 3 methods
  for (const auto& r : *result) {
    ASSERT_EQ(r.case_name, "far from origin");
    const std::string where = r.variant + " " + to_string(r.test) + " " + to_string(r.method);
    if (r.test == IntersectTest::watertight) {
      EXPECT_EQ(r.odd_rays, 0u) << where;
    }
    EXPECT_EQ(r.differ_from_brute, 0u) << where;
    EXPECT_EQ(r.differ_across_threads, 0u) << where;
    EXPECT_EQ(r.nonfinite_pixels, 0u) << where;
  }
}

}  // namespace
}  // namespace rvx
