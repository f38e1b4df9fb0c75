// Head-surface extraction and decimation on a synthetic "head": a ball with an inner cavity and
// a detached speck. Only the outer surface may remain, closed, and at the requested face count.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <unistd.h>

#include "bench/head_mesh.h"
#include "io/volume_io.h"

namespace rvx {
namespace {

namespace fs = std::filesystem;

class HeadMesh : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rvx_head_mesh_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    Volume v;
    v.geometry.dims = {48, 44, 40};
    v.geometry.spacing_mm = {1.0, 1.0, 1.0};
    v.geometry.origin_mm = {-23.5, -21.5, -19.5};
    std::vector<std::uint8_t> vox(v.geometry.voxel_count(), 0);
    for (int k = 0; k < 40; ++k)
      for (int j = 0; j < 44; ++j)
        for (int i = 0; i < 48; ++i) {
          const glm::dvec3 p = v.geometry.index_to_world({double(i), double(j), double(k)});
          const double r = glm::length(p);
          std::uint8_t value = 0;
          if (r < 16.0) value = 200;
          if (r < 7.0) value = 0;  // inner cavity: must not give an inner surface
          if (glm::length(p - glm::dvec3(20, 18, 16)) < 1.5) value = 200;  // speck: dropped
          vox[v.geometry.linear_index(i, j, k)] = value;
        }
    v.voxels = std::move(vox);
    path_ = (dir_ / "ball.nii.gz").string();
    ASSERT_TRUE(write_volume_file(path_, v).ok());
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string path_;
};

TEST_F(HeadMesh, ExtractsOnlyTheClosedOuterSurface) {
  auto mesh = extract_head_surface(path_, {});
  ASSERT_TRUE(mesh.ok()) << mesh.error();
  EXPECT_GT(mesh->triangles.size(), 500u);
  EXPECT_EQ(open_edge_count(*mesh), 0u);
  // Every vertex lies near the outer sphere (radius 16 mm; the mask is meshed at 2 mm).
  for (const auto& v : mesh->vertices) {
    const double r = glm::length(glm::dvec3(v));
    ASSERT_GT(r, 12.0);
    ASSERT_LT(r, 20.0);
  }
}

TEST_F(HeadMesh, DecimatesAndSplitsToTheRequestedCount) {
  auto mesh = extract_head_surface(path_, {});
  ASSERT_TRUE(mesh.ok());
  for (std::size_t target : {100u, 564u}) {
    auto d = resample_mesh_faces(*mesh, target);
    ASSERT_TRUE(d.ok());
    EXPECT_NEAR(double(d->triangles.size()), double(target), 0.01 * target);
    EXPECT_EQ(open_edge_count(*d), 0u);
  }
  // Above the extracted count: decimate to a quarter, split each face in four (exact when the
  // quarter is below the extracted count, as 1M is for ch2).
  const std::size_t big = 4 * (mesh->triangles.size() - 10);
  auto up = resample_mesh_faces(*mesh, big);
  ASSERT_TRUE(up.ok());
  EXPECT_EQ(up->triangles.size(), big);
  auto up16 = resample_mesh_faces(*mesh, 4 * (mesh->triangles.size() + 10));
  ASSERT_TRUE(up16.ok());
  EXPECT_NEAR(double(up16->triangles.size()), 4.0 * (mesh->triangles.size() + 10), 0.01 * 4.0 * mesh->triangles.size());
  EXPECT_EQ(open_edge_count(*up), 0u);
  const TriangleMesh split = split_at_edge_midpoints(*mesh);
  EXPECT_EQ(split.triangles.size(), 4 * mesh->triangles.size());
  auto area = [](const TriangleMesh& m) {
    double a = 0;
    for (const auto& t : m.triangles)
      a += 0.5 * glm::length(glm::cross(glm::dvec3(m.vertices[t.y] - m.vertices[t.x]),
                                        glm::dvec3(m.vertices[t.z] - m.vertices[t.x])));
    return a;
  };
  EXPECT_NEAR(area(split), area(*mesh), 1e-4 * area(*mesh));
}

TEST_F(HeadMesh, CachesMeshesAndRegeneratesDamagedFiles) {
  setenv("RVX_CACHE_DIR", (dir_ / "cache").c_str(), 1);
  std::string log;
  auto first = cached_head_meshes(path_, {}, {200, 400}, &log);
  ASSERT_TRUE(first.ok()) << first.error();
  EXPECT_NE(log.find("extracting"), std::string::npos);
  log.clear();
  auto second = cached_head_meshes(path_, {}, {200, 400}, &log);
  ASSERT_TRUE(second.ok());
  EXPECT_TRUE(log.empty()) << log;  // all from the cache
  EXPECT_EQ((*second)[1].triangles, (*first)[1].triangles);
  // Damage every cached file: they are regenerated, not trusted.
  for (const auto& e : fs::directory_iterator(dir_ / "cache")) std::ofstream(e.path()) << "junk";
  auto third = cached_head_meshes(path_, {}, {200, 400}, &log);
  ASSERT_TRUE(third.ok());
  EXPECT_EQ((*third)[0].triangles.size(), (*first)[0].triangles.size());
  unsetenv("RVX_CACHE_DIR");
}

TEST(HeadMeshInput, MissingFileIsAnErrorNamingIt) {
  auto mesh = extract_head_surface("/nonexistent/head.nii.gz", {});
  ASSERT_FALSE(mesh.ok());
  EXPECT_NE(mesh.error().find("/nonexistent/head.nii.gz"), std::string::npos);
  auto cached = cached_head_meshes("/nonexistent/head.nii.gz", {}, {100});
  ASSERT_FALSE(cached.ok());
  EXPECT_NE(cached.error().find("/nonexistent/head.nii.gz"), std::string::npos);
}

}  // namespace
}  // namespace rvx

TEST(HeadMeshCache, CorruptedOrTruncatedCacheIsNeverReadAsGeometry) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("rvx_cache_" + std::to_string(::getpid()) + ".bin")).string();
  const rvx::TriangleMesh box = rvx::make_box({0, 0, 0}, {1, 2, 3});
  ASSERT_TRUE(rvx::write_mesh_cache(path, box).ok());
  rvx::TriangleMesh back;
  ASSERT_TRUE(rvx::read_mesh_cache(path, back));
  EXPECT_EQ(back.vertices, box.vertices);
  EXPECT_EQ(back.triangles, box.triangles);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // One flipped bit inside a vertex coordinate: still a valid mesh, caught by the checksum.
  std::string flipped = bytes;
  flipped[24 + 5] ^= 0x10;
  std::ofstream(path, std::ios::binary) << flipped;
  EXPECT_FALSE(rvx::read_mesh_cache(path, back));
  std::ofstream(path, std::ios::binary) << bytes.substr(0, bytes.size() - 10);
  EXPECT_FALSE(rvx::read_mesh_cache(path, back));
  std::filesystem::remove(path);
}
