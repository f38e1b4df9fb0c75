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
  EXPECT_NE(bad.error().find(path + ": placement 't=1'"), std::string::npos) << bad.error();
  EXPECT_EQ(bad.error_value().field, "meshes.transform");
  fs::remove(path);
}

TEST(MeshFiles, OutOfRangeIndicesAndNanAreRefused) {
  const std::string off = temp_path("bad.off");
  std::ofstream(off) << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n";
  EXPECT_EQ(read_mesh_file(off).error(), off + ": line 6: face 0 refers to vertex 5 but the file has 3 vertices");
  const std::string obj = temp_path("bad.obj");
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n";
  auto r = read_mesh_file(obj);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find(obj + ":"), std::string::npos) << r.error();
  fs::remove(off);
  fs::remove(obj);
}

TEST(MeshFiles, BinaryAndAsciiStlByHand) {
  const std::string bin = temp_path("tri_bin.stl");
  {
    std::ofstream out(bin, std::ios::binary);
    out << std::string(80, ' ');
    const std::uint32_t n = 1;
    out.write(reinterpret_cast<const char*>(&n), 4);
    const float f[12] = {0, 0, 1, 1, 2, 3, 4, 2, 3, 1, 5, 3};  // normal, then 3 vertices
    out.write(reinterpret_cast<const char*>(f), sizeof f);
    out.write("\0\0", 2);
  }
  auto b = read_mesh_file(bin);
  ASSERT_TRUE(b.ok()) << b.error();
  ASSERT_EQ(b->triangles.size(), 1u);
  ASSERT_EQ(b->vertices.size(), 3u);
  EXPECT_EQ(b->vertices[b->triangles[0][1]], glm::vec3(4, 2, 3));
  const std::string ascii = temp_path("tri_ascii.stl");
  std::ofstream(ascii) << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 1 2 3\nvertex 4 2 3\nvertex 1 5 3\n"
                          "endloop\nendfacet\nendsolid t\n";
  auto a = read_mesh_file(ascii);
  ASSERT_TRUE(a.ok()) << a.error();
  ASSERT_EQ(a->triangles.size(), 1u);
  EXPECT_EQ(a->vertices[a->triangles[0][2]], glm::vec3(1, 5, 3));
  fs::remove(bin);
  fs::remove(ascii);
}

TEST(MeshFiles, RoundTripThroughEveryFormat) {
  const TriangleMesh box = make_box({-1, -2, -3}, {1, 2, 3});
  for (const char* ext : {"off", "obj", "stl", "ply"}) {
    SCOPED_TRACE(ext);
    const std::string path = temp_path(std::string("box.") + ext);
    ASSERT_TRUE(write_mesh_file(path, box).ok());
    auto back = read_mesh_file(path);
    ASSERT_TRUE(back.ok()) << back.error();
    EXPECT_EQ(back->triangles.size(), box.triangles.size());
    EXPECT_EQ(back->vertices.size(), box.vertices.size());
    fs::remove(path);
  }
}

// femur.off from CGAL's data (unit-sized): scaled to millimetres and moved into patient space.
TEST(MeshFiles, FemurPlacedInPatientSpace) {
  const std::string tarball = "/usr/share/doc/libcgal-dev/data.tar.gz";
  if (!fs::exists(tarball)) GTEST_SKIP() << "libcgal-dev data not installed";
  const fs::path dir = fs::temp_directory_path() / ("rvx_femur_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string cmd = "tar -xzf " + tarball + " -C " + dir.string() + " data/meshes/femur.off";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string path = (dir / "data/meshes/femur.off").string();
  std::ifstream head(path);
  std::string magic;
  std::size_t nv = 0, nf = 0;
  head >> magic >> nv >> nf;
  SceneRequest req;
  req.meshes.push_back({path, std::nullopt, std::nullopt, "s=100;t=10,-20,300"});
  auto scene = load_scene(req);
  ASSERT_TRUE(scene.ok()) << scene.error();
  const TriangleMesh& m = scene->meshes[0];
  EXPECT_EQ(m.vertices.size(), nv);
  EXPECT_EQ(m.triangles.size(), nf);  // all triangles already
  glm::dvec3 lo(1e30), hi(-1e30), wlo(1e30), whi(-1e30);
  const auto world = m.world_vertices();
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    lo = glm::min(lo, glm::dvec3(m.vertices[i]));
    hi = glm::max(hi, glm::dvec3(m.vertices[i]));
    wlo = glm::min(wlo, world[i]);
    whi = glm::max(whi, world[i]);
  }
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(wlo[c], 100.0 * lo[c] + glm::dvec3(10, -20, 300)[c], 1e-9);
    EXPECT_NEAR(whi[c], 100.0 * hi[c] + glm::dvec3(10, -20, 300)[c], 1e-9);
  }
  fs::remove_all(dir);
}
