// Mesh placement transforms and bad mesh files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "io/mesh_io.h"
#include "io/scene_loader.h"

namespace fs = std::filesystem;
using namespace rvx;

namespace {

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("rvx_mesh_" + std::to_string(getpid()) + "_" + name)).string();
}

glm::dvec3 apply(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

void expect_near(const glm::dvec3& a, const glm::dvec3& b) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-12) << "component " << c;
}

}  // namespace

TEST(MeshTransform, ScaleThenRotateThenTranslate) {
  auto m = parse_mesh_transform("t=1,2,3;r=0,0,90;s=2");
  ASSERT_TRUE(m.ok()) << m.error();
  // (1,0,0) -> scale (2,0,0) -> 90 deg about z (0,2,0) -> translate (1,4,3).
  expect_near(apply(*m, {1, 0, 0}), {1, 4, 3});
  auto same = parse_mesh_transform(" s=2 ; r=0,0,90; t=1,2,3");
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(*same, *m);
}

TEST(MeshTransform, RotationsApplyAboutXThenYThenZ) {
  auto m = parse_mesh_transform("r=90,90,0");
  ASSERT_TRUE(m.ok());
  // x first: (0,1,0) -> (0,0,1); then y: (0,0,1) -> (1,0,0).
  expect_near(apply(*m, {0, 1, 0}), {1, 0, 0});
  auto k = parse_mesh_transform("s=1,2,3");
  ASSERT_TRUE(k.ok());
  expect_near(apply(*k, {1, 1, 1}), {1, 2, 3});
}

TEST(MeshTransform, MatrixFileRowByRow) {
  const std::string path = temp_path("m.txt");
  std::ofstream(path) << "0 -1 0 10\n1 0 0 20\n0 0 1 30\n0 0 0 1\n";
  auto m = parse_mesh_transform(path);
  ASSERT_TRUE(m.ok()) << m.error();
  expect_near(apply(*m, {1, 0, 0}), {10, 21, 30});
  std::ofstream(path) << "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1\n";
  EXPECT_NE(parse_mesh_transform(path).error().find("not affine"), std::string::npos);
  std::ofstream(path) << "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0\n";
  EXPECT_NE(parse_mesh_transform(path).error().find("16 numbers"), std::string::npos);
  std::ofstream(path) << "1 0 0 0 0 1 0 0 0 0 x 0 0 0 0 1\n";
  EXPECT_NE(parse_mesh_transform(path).error().find("non-number 'x'"), std::string::npos);
  fs::remove(path);
}

TEST(MeshTransform, BadSpecsAreRefused) {
  EXPECT_NE(parse_mesh_transform("t=1,2").error().find("needs three numbers"), std::string::npos);
  EXPECT_NE(parse_mesh_transform("q=1,2,3").error().find("expected parts"), std::string::npos);
  EXPECT_NE(parse_mesh_transform("s=0").error().find("must not be zero"), std::string::npos);
  EXPECT_NE(parse_mesh_transform("t=1,2,3;t=1,2,3").error().find("given twice"), std::string::npos);
  EXPECT_NE(parse_mesh_transform("t=1,nan,3").error().find("needs three numbers"), std::string::npos);
  EXPECT_NE(parse_mesh_transform("/no/such/matrix.txt").error().find("no such matrix file"), std::string::npos);
}

TEST(MeshTransform, LoadScenePlacesTheMesh) {
  const std::string path = temp_path("tri.off");
  std::ofstream(path) << "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  SceneRequest req;
  req.meshes.push_back({path, glm::vec3(1, 0, 0), 0.5f, "t=100,0,0;s=10"});
  auto scene = load_scene(req);
  ASSERT_TRUE(scene.ok()) << scene.error();
  ASSERT_EQ(scene->meshes.size(), 1u);
  EXPECT_EQ(scene->meshes[0].triangles.size(), 2u);  // the quad, triangulated
  const auto world = scene->meshes[0].world_vertices();
  expect_near(world[2], {110, 10, 0});
  EXPECT_FLOAT_EQ(scene->meshes[0].rgba.a, 0.5f);
  req.meshes[0].transform = "t=1";
  auto bad = load_scene(req);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().find(path + ": --mesh-transform 't=1'"), std::string::npos) << bad.error();
  fs::remove(path);
}

TEST(MeshFiles, OutOfRangeIndicesAndNanAreRefused) {
  const std::string off = temp_path("bad.off");
  std::ofstream(off) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n";
  EXPECT_EQ(read_mesh_file(off).error(), off + ": face 0 refers to vertex 5 but the file has 3 vertices");
  const std::string obj = temp_path("bad.obj");
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n";
  auto r = read_mesh_file(obj);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find(obj + ":"), std::string::npos) << r.error();
  fs::remove(off);
  fs::remove(obj);
}
