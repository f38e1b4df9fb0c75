// The strict mesh readers: every case the robustness review found (crashes, endless loops,
// unbounded allocation, silently dropped faces) is refused with a message naming the element,
// and the valid variants OpenMesh refused (binary OFF, OFF with colours) load.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/mesh_io.h"
#include "io/mesh_parsers.h"
#include "io/polygon_triangulation.h"

namespace fs = std::filesystem;
using namespace rvx;

namespace {

std::string temp_file(const std::string& name, const std::string& bytes) {
  const std::string path = (fs::temp_directory_path() / ("rvx_mesh_" + std::to_string(getpid()) + "_" + name)).string();
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string error_of(const std::string& bytes, const std::string& ext) {
  auto m = parse_mesh(bytes, ext);
  return m.ok() ? "(loaded " + std::to_string(m->triangles.size()) + " triangles)" : m.error();
}

const char* kCubeOffHeader = "OFF\n8 6 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n";
const char* kCubeFaces[6] = {"0 2 3 1", "4 5 7 6", "0 1 5 4", "2 6 7 3", "0 4 6 2", "1 3 7 5"};

double area(const TriangleMesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles)
    a += 0.5 * glm::length(glm::cross(glm::dvec3(m.vertices[t.y] - m.vertices[t.x]),
                                      glm::dvec3(m.vertices[t.z] - m.vertices[t.x])));
  return a;
}

}  // namespace

TEST(MeshReaders, MalformedPlyHeadersAreRefusedWithoutCrashOrLoop) {
  // OpenMesh: segfault in _PLYReader_::can_u_read, and an endless loop.
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n", "ply"),
            "PLY header line 3: property before any element");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelem", "ply"), "PLY header line 3: unknown keyword 'elem'");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 3\n", "ply"), "PLY header has no end_header line");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 9999999999\nproperty float x\nproperty float y\n"
                     "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n",
                     "ply"),
            "PLY header claims 9999999999 vertices (at most 4294967295 supported)");
}

TEST(MeshReaders, NegativeOffFaceCountIsRefusedBeforeAllocating) {
  // OpenMesh ate 4.2 GB in 30 s on this face.
  EXPECT_EQ(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n", "off"),
            "line 6: face 0 has a vertex count of -3 (at least 3 needed)");
  EXPECT_EQ(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n", "off"),
            "line 6: face 0 lists 3 values for its 2000000000 vertex indices");
  EXPECT_EQ(error_of("OFF\n3 4000000000 0\n0 0 0\n", "off"),
            "OFF header claims 3 vertices and 4000000000 faces, more than the 6 bytes that follow");
}

TEST(MeshReaders, OutOfRangeIndicesAndNonFiniteCoordinatesAreRefused) {
  const std::string ply_head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                               "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_EQ(error_of(ply_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 99\n", "ply"),
            "face 0 refers to vertex 99 but the file has 3 vertices");
  EXPECT_EQ(error_of(ply_head + "0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "ply"), "vertex 1 has a non-finite coordinate");
  // Indices beyond any integer type (libFuzzer's mesh campaign: the message's conversion of
  // 1.27778e+22 to an integer was undefined) and fractional ones are named as written.
  const std::string ply_double = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                 "property float z\nelement face 1\nproperty list uchar double vertex_indices\nend_header\n";
  std::string verts(36, '\0'), face(1, '\3');
  for (const double i : {0.0, 1.0, 1.27778e22}) face.append(reinterpret_cast<const char*>(&i), 8);
  EXPECT_EQ(error_of(ply_double + verts + face, "ply"), "face 0 refers to vertex 1.27778e+22 but the file has 3 vertices");
  EXPECT_EQ(error_of(ply_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 1.5\n", "ply"), "face 0 refers to vertex 1.5 but the file has 3 vertices");
  EXPECT_EQ(error_of("v 0 0 0\nv nan 10 0\nv 0 1 0\nf 1 2 3\n", "obj"), "line 2: vertex 1 has a non-finite coordinate");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "obj"),
            "line 4: face 0 refers to vertex 4 but the file has 3 vertices");
  EXPECT_EQ(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1e300 0\n3 0 1 2\n", "off"),
            "line 5: vertex 2 has a non-finite coordinate");
  // Binary STL: one triangle with a NaN vertex (OpenMesh merged it into another vertex).
  std::string stl(84 + 50, '\0');
  const std::uint32_t one = 1;
  std::memcpy(&stl[80], &one, 4);
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, std::nanf(""), 0};
  std::memcpy(&stl[84 + 12], v, 36);
  EXPECT_EQ(error_of(stl, "stl"), "triangle 0 has a non-finite vertex coordinate");
  stl.resize(84 + 49);
  EXPECT_EQ(error_of(stl, "stl"), "binary STL header says 1 triangles (134 bytes) but the file has 133 bytes");
}

TEST(MeshReaders, OffFacesWithColoursKeepEveryFace) {
  // OpenMesh kept 1 of the cube's 12 triangles when faces carry "255 0 0".
  std::string off = kCubeOffHeader;
  for (const char* f : kCubeFaces) off += std::string("4 ") + f + " 255 0 0\n";
  auto m = parse_mesh(off, "off");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->vertices.size(), 8u);
  EXPECT_EQ(m->triangles.size(), 12u);
  EXPECT_NEAR(area(*m), 6.0, 1e-6);
  // A colour is 1, 3 or 4 values; two values after the indices are not a colour.
  EXPECT_EQ(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 7 8\n", "off"),
            "line 6: face 0 has 2 values after its 3 vertex indices (a colour is 1, 3 or 4 values)");
}

TEST(MeshReaders, BinaryOffLoads) {
  std::string b = "OFF BINARY\n";
  auto put32 = [&](std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) b.push_back(char((v >> s) & 0xff));
  };
  put32(4), put32(2), put32(0);
  const float p[4][3] = {{0, 0, 0}, {2, 0, 0}, {2, 3, 0}, {0, 3, 0}};
  for (const auto& q : p)
    for (float c : q) put32(std::bit_cast<std::uint32_t>(c));
  put32(3), put32(0), put32(1), put32(2), put32(0);  // no colour
  put32(3), put32(0), put32(2), put32(3), put32(3);  // RGB colour
  for (int c = 0; c < 3; ++c) put32(std::bit_cast<std::uint32_t>(0.5f));
  auto m = parse_mesh(b, "off");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->triangles.size(), 2u);
  EXPECT_NEAR(area(*m), 6.0, 1e-6);
  b.resize(b.size() - 5);
  EXPECT_EQ(error_of(b, "off"), "file ends inside face 1");
}

TEST(MeshReaders, ConcavePolygonKeepsItsNotch) {
  // A U: the 3x3 square minus the notch [1,2]x[1,3]; area 9 - 2 = 7. A fan from vertex 0
  // covers the notch (area 9 with overlaps) or misses parts.
  const std::string off = "OFF\n8 1 0\n0 0 0\n3 0 0\n3 3 0\n2 3 0\n2 1 0\n1 1 0\n1 3 0\n0 3 0\n8 0 1 2 3 4 5 6 7\n";
  auto m = parse_mesh(off, "off");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->triangles.size(), 6u);
  EXPECT_NEAR(area(*m), 7.0, 1e-6);
  // No triangle covers the notch's centre (1.5, 2): every triangle is inside the U.
  for (const auto& t : m->triangles) {
    const glm::vec2 a(m->vertices[t.x]), b(m->vertices[t.y]), c(m->vertices[t.z]), q(1.5f, 2.0f);
    auto side = [](glm::vec2 u, glm::vec2 v, glm::vec2 w) { return (v.x - u.x) * (w.y - u.y) - (v.y - u.y) * (w.x - u.x); };
    const bool inside = side(a, b, q) > 0 && side(b, c, q) > 0 && side(c, a, q) > 0;
    EXPECT_FALSE(inside);
  }
  // The same U written clockwise gives the same area.
  auto cw = parse_mesh("v 0 0 0\nv 0 3 0\nv 1 3 0\nv 1 1 0\nv 2 1 0\nv 2 3 0\nv 3 3 0\nv 3 0 0\nf 1 2 3 4 5 6 7 8\n", "obj");
  ASSERT_TRUE(cw.ok()) << cw.error();
  EXPECT_NEAR(area(*cw), 7.0, 1e-6);
}

TEST(MeshReaders, PolygonsNeedThreeVertices) {
  std::vector<glm::vec3> pts = {{0, 0, 0}, {2, 2, 0}};
  std::vector<unsigned> two = {0, 1};
  std::vector<glm::uvec3> out;
  EXPECT_EQ(triangulate_polygon(pts, two, out), "polygon has fewer than 3 vertices");
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
                     "ply"),
            "face 0 has 2 vertices (at least 3 needed)");
}

TEST(MeshReaders, TruncatedFilesAreRefused) {
  std::string off = kCubeOffHeader;
  for (const char* f : kCubeFaces) off += std::string("4 ") + f + "\n";
  EXPECT_EQ(error_of(off.substr(0, off.size() - 10), "off"), "file ends after 5 of its 6 faces");
  const std::string stl = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  EXPECT_EQ(error_of(stl, "stl"), "file ends without 'endsolid' after 1 facets (truncated?)");
  EXPECT_EQ(error_of(stl + "endsolid x\n", "stl"), "(loaded 1 triangles)");
  EXPECT_EQ(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "obj"), "line 4: face 0 has fewer than 3 vertices");
}

TEST(MeshReaders, PointCloudsAndEmptyMeshesSayWhy) {
  EXPECT_EQ(error_of("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "off"), "file holds no faces");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                     "end_header\n0 0 0\n",
                     "ply"),
            "file holds no faces (a point cloud?)");
  std::string stl(84, '\0');
  EXPECT_EQ(error_of(stl, "stl"), "file holds no faces (binary STL with 0 triangles)");
}

TEST(MeshReaders, BinaryPlyBothEndiannesses) {
  for (const bool big : {false, true}) {
    std::string b = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                    "property uchar red\nelement face 1\nproperty list uchar uint vertex_indices\nproperty int flags\n"
                    "end_header\n";
    auto raw = [&](const void* p, int n) {
      std::string s(static_cast<const char*>(p), std::size_t(n));
      if (big) std::reverse(s.begin(), s.end());
      b += s;
    };
    const double p[3][3] = {{0, 0, 0}, {4, 0, 0}, {0, 5, 0}};
    for (const auto& q : p) {
      for (double c : q) raw(&c, 8);
      b.push_back('\x7f');
    }
    b.push_back('\3');
    for (std::uint32_t i : {0u, 1u, 2u}) raw(&i, 4);
    const std::int32_t flags = -1;
    raw(&flags, 4);
    auto m = parse_mesh(b, "ply");
    ASSERT_TRUE(m.ok()) << m.error();
    EXPECT_EQ(m->triangles.size(), 1u);
    EXPECT_NEAR(area(*m), 10.0, 1e-9);
  }
}

TEST(MeshReaders, RealFilesFromCgal) {
  const std::string dir = "/tmp/rvx_cgal_data/data/meshes";
  const std::string tar = "/usr/share/doc/libcgal-demo/data.tar.gz";
  if (!fs::exists(tar)) GTEST_SKIP() << "libcgal-demo not installed";
  fs::create_directories("/tmp/rvx_cgal_data");
  if (!fs::exists(dir + "/mesh_with_colors.off"))
    ASSERT_EQ(std::system(("tar xzf " + tar + " -C /tmp/rvx_cgal_data data/meshes").c_str()), 0);
  // CGAL's coloured OFF: 8 vertices, three coloured triangles and one coloured pentagon.
  auto colours = read_mesh_file(dir + "/mesh_with_colors.off");
  ASSERT_TRUE(colours.ok()) << colours.error();
  EXPECT_EQ(colours->vertices.size(), 8u);
  EXPECT_EQ(colours->triangles.size(), 3u + 3u);
  // femur.off: 3,897 vertices and 7,798 triangles in its header.
  auto femur = read_mesh_file(dir + "/femur.off");
  ASSERT_TRUE(femur.ok()) << femur.error();
  EXPECT_EQ(femur->vertices.size(), 3897u);
  EXPECT_EQ(femur->triangles.size(), 7798u);
  EXPECT_EQ(open_edge_count(*femur), 0u);
  // sphere.stl is a closed triangle soup: merging identical vertices closes it again.
  auto sphere = read_mesh_file(dir + "/sphere.stl");
  ASSERT_TRUE(sphere.ok()) << sphere.error();
  EXPECT_EQ(open_edge_count(*sphere), 0u);
}

TEST(MeshReaders, WrittenMeshesReadBackInEveryFormat) {
  const TriangleMesh box = make_box({-1, -2, -3}, {4, 5, 6});
  for (const std::string ext : {"off", "obj", "stl", "ply"}) {
    const std::string path = temp_file("round." + ext, "");
    ASSERT_TRUE(write_mesh_file(path, box).ok()) << ext;
    auto back = read_mesh_file(path);
    fs::remove(path);
    ASSERT_TRUE(back.ok()) << ext << ": " << back.error();
    EXPECT_EQ(back->triangles.size(), 12u) << ext;
    EXPECT_EQ(back->vertices.size(), 8u) << ext;
    EXPECT_NEAR(area(*back), 2 * (5.0 * 7 + 5.0 * 9 + 7.0 * 9), 1e-4) << ext;
  }
}

TEST(MeshReaders, FifoAndFolderAreRefusedWithoutBlocking) {
  const std::string fifo = (fs::temp_directory_path() / ("rvx_mesh_fifo_" + std::to_string(getpid()) + ".off")).string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  auto m = read_mesh_file(fifo);
  fs::remove(fifo);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error(), fifo + ": not a regular file (a pipe or device cannot be read as a mesh)");
  auto d = read_mesh_file(fs::temp_directory_path().string());
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().find("is a folder"), std::string::npos);
}
