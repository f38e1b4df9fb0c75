#include <gtest/gtest.h>

#include <limits>

#include <cmath>

#include "scene/mesh.h"

namespace rvx {
namespace {

TEST(Mesh, GeneratedSolidsAreClosed) {
  EXPECT_EQ(open_edge_count(make_box({0, 0, 0}, {1, 2, 3})), 0u);
  EXPECT_EQ(open_edge_count(make_sphere({0, 0, 0}, 5.0, 8, 12)), 0u);
  EXPECT_EQ(open_edge_count(make_cylinder(2.0, 10.0, 16)), 0u);
}

TEST(Mesh, RemovingAFaceOpensThreeEdges) {
  TriangleMesh box = make_box({0, 0, 0}, {1, 1, 1});
  box.triangles.pop_back();
  EXPECT_EQ(open_edge_count(box), 3u);
}

TEST(Mesh, ValidateNamesTheProblem) {
  TriangleMesh m = make_box({0, 0, 0}, {1, 1, 1});
  EXPECT_EQ(m.validate(), "");
  m.vertices[3].y = std::nanf("");
  EXPECT_NE(m.validate().find("vertex 3"), std::string::npos);
  m = make_box({0, 0, 0}, {1, 1, 1});
  m.triangles[2].z = 8;
  EXPECT_NE(m.validate().find("triangle 2"), std::string::npos);
}

TEST(Mesh, TransformPlacesVertices) {
  TriangleMesh m = make_box({0, 0, 0}, {1, 1, 1});
  m.transform[3] = glm::dvec4(10.0, -5.0, 2.0, 1.0);  // translation
  const auto w = m.world_vertices();
  EXPECT_DOUBLE_EQ(w[7].x, 11.0);
  EXPECT_DOUBLE_EQ(w[7].y, -4.0);
  EXPECT_DOUBLE_EQ(w[7].z, 3.0);
}

// Without the geometry walk (render() with prepared faces) a bad vertex or index goes
// unnoticed, while colour and placement are still checked.
TEST(Mesh, ValidateWithoutGeometryChecksOnlyColourAndPlacement) {
  TriangleMesh m = make_box({0, 0, 0}, {1, 1, 1});
  m.vertices[2].y = std::numeric_limits<float>::quiet_NaN();
  m.triangles[3].z = 99;
  EXPECT_FALSE(m.validate().empty());
  EXPECT_TRUE(m.validate(false).empty());
  m.rgba.a = 1.5f;
  EXPECT_FALSE(m.validate(false).empty());
  m.rgba.a = 0.5f;
  m.transform[3][0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(m.validate(false).empty());
}

}  // namespace
}  // namespace rvx
