// Bad NIfTI headers are refused before anything is allocated; real NIfTI files keep their types.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/volume_io.h"

namespace fs = std::filesystem;
using namespace rvx;

namespace {

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("rvx_rob_" + std::to_string(getpid()) + "_" + name)).string();
}

// A valid 4x3x2 int16 NIfTI-1 file, written by hand so each field can be broken.
std::vector<char> nifti_bytes(std::int16_t dims0 = 3, std::array<std::int16_t, 3> dims = {4, 3, 2}) {
  std::vector<char> h(352, 0);
  auto put32 = [&](int off, std::int32_t v) { std::memcpy(&h[std::size_t(off)], &v, 4); };
  auto put16 = [&](int off, std::int16_t v) { std::memcpy(&h[std::size_t(off)], &v, 2); };
  auto putf = [&](int off, float v) { std::memcpy(&h[std::size_t(off)], &v, 4); };
  put32(0, 348);
  put16(40, dims0);
  for (int d = 0; d < 3; ++d) put16(42 + 2 * d, dims[std::size_t(d)]);
  for (int d = 3; d < 7; ++d) put16(42 + 2 * d, 1);
  put16(70, 4);   // int16
  put16(72, 16);  // bitpix
  putf(76, 1.f);
  for (int d = 1; d <= 3; ++d) putf(76 + 4 * d, 1.f);
  putf(108, 352.f);  // vox_offset
  putf(112, 1.f);    // scl_slope
  std::memcpy(&h[344], "n+1", 4);
  const std::size_t n = std::size_t(std::max<int>(dims[0], 0)) * std::max<int>(dims[1], 0) * std::max<int>(dims[2], 0);
  for (std::size_t i = 0; i < n && n < 1000; ++i) {
    const std::int16_t v = std::int16_t(i * 3 - 10);
    h.insert(h.end(), reinterpret_cast<const char*>(&v), reinterpret_cast<const char*>(&v) + 2);
  }
  return h;
}

std::string write_file(const std::string& name, const std::vector<char>& bytes, bool gz = false) {
  const std::string path = temp_path(name);
  if (gz) {
    gzFile f = gzopen(path.c_str(), "wb");
    gzwrite(f, bytes.data(), unsigned(bytes.size()));
    gzclose(f);
  } else {
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  }
  return path;
}

std::string error_of(const std::string& path) {
  auto v = read_volume(path);
  fs::remove(path);
  return v.ok() ? "(loaded)" : v.error();
}

}  // namespace

TEST(NiftiRobustness, HandWrittenHeaderReads) {
  const std::string path = write_file("good.nii", nifti_bytes());
  auto v = read_volume(path);
  fs::remove(path);
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_EQ(v->geometry.dims, glm::ivec3(4, 3, 2));
  EXPECT_STREQ(v->datatype_name(), "int16");
  EXPECT_EQ(v->value(0, 0, 0), -10);
  EXPECT_EQ(v->value(3, 2, 1), 23 * 3 - 10);
}

TEST(NiftiRobustness, InconsistentDimsAreRefused) {
  const std::string path = write_file("zero.nii", nifti_bytes(3, {4, 0, 2}));
  EXPECT_EQ(error_of(path), path + ": inconsistent header: dim[2] = 0 with dim[0] = 3");
  const std::string p2 = write_file("ndim.nii", nifti_bytes(9));
  EXPECT_EQ(error_of(p2), p2 + ": inconsistent header: dim[0] = 9 (must be 1..7)");
  auto bytes = nifti_bytes();
  const std::int16_t bitpix = 8;  // does not match int16
  std::memcpy(&bytes[72], &bitpix, 2);
  const std::string p3 = write_file("bitpix.nii", bytes);
  EXPECT_EQ(error_of(p3), p3 + ": inconsistent header: bitpix 8 does not match datatype 4");
}

TEST(NiftiRobustness, AbsurdSizesAreRefusedBeforeAllocating) {
  // 30000^3 int16 voxels = 50 TiB: refused from the header alone.
  const std::string path = write_file("huge.nii", nifti_bytes(3, {30000, 30000, 30000}));
  const std::string why = error_of(path);
  EXPECT_NE(why.find("absurd image size"), std::string::npos) << why;
  const std::string p2 = write_file("big.nii.gz", nifti_bytes(3, {2000, 2000, 1000}), true);
  const std::string w2 = error_of(p2);
  EXPECT_NE(w2.find("compressed bytes cannot hold the 8000000352 bytes the header needs"), std::string::npos) << w2;
}

TEST(NiftiRobustness, TruncatedDataIsRefused) {
  auto bytes = nifti_bytes();
  bytes.resize(bytes.size() - 10);
  const std::string path = write_file("short.nii", bytes);
  EXPECT_EQ(error_of(path), path + ": file holds 390 bytes but the header needs 400 (truncated or wrong dims)");
  const std::string gz = write_file("short.nii.gz", bytes, true);
  EXPECT_EQ(error_of(gz), gz + ": file holds 390 uncompressed bytes but the header needs 400 (truncated or wrong dims)");
}

TEST(NiftiRobustness, HeaderTooShortAndEmptyFile) {
  const std::string path = write_file("tiny.nii", std::vector<char>(100, 1));
  EXPECT_NE(error_of(path).find("too short for a NIfTI header"), std::string::npos);
  const std::string empty = write_file("empty.nii", {});
  EXPECT_EQ(error_of(empty), empty + ": file is empty");
}

TEST(NiftiRobustness, LabelAtlasKeepsIntegerLabels) {
  const std::string aal = "/usr/share/mricron/templates/aal.nii.gz";
  if (!fs::exists(aal)) GTEST_SKIP() << "mricron-data not installed";
  auto v = read_volume(aal);
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_STREQ(v->datatype_name(), "uint8");
  // The label list next to the atlas: "index name code" per line; the largest index is the
  // largest voxel value.
  std::ifstream txt("/usr/share/mricron/templates/aal.nii.txt");
  int index = 0, max_index = 0;
  std::string name, code;
  while (txt >> index >> name >> code) max_index = std::max(max_index, index);
  ASSERT_GT(max_index, 0);
  const auto [lo, hi] = v->value_range();
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, double(max_index));
}

TEST(VolumeDispatch, UnknownFileIsRefusedClearly) {
  const std::string path = temp_path("notes.xyz");
  std::ofstream(path) << "hello";
  EXPECT_EQ(error_of(path), path + ": unsupported volume format '.xyz' (expected a DICOM folder or file, .nii, .nii.gz, .mha or .mhd)");
  EXPECT_NE(read_volume("/nonexistent/ct.nii.gz").error().find("file not found"), std::string::npos);
}

namespace {

// The same header with an sform (and no qform): srow rows in RAS mm.
std::vector<char> nifti_with_sform(const double srow[3][4], short qform_code, short sform_code) {
  auto h = nifti_bytes();
  auto put16 = [&](int off, std::int16_t v) { std::memcpy(&h[std::size_t(off)], &v, 2); };
  auto putf = [&](int off, float v) { std::memcpy(&h[std::size_t(off)], &v, 4); };
  put16(252, qform_code);
  put16(254, sform_code);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) putf(280 + 16 * r + 4 * c, float(srow[r][c]));
  // pixdim: the column lengths of the sform
  for (int c = 0; c < 3; ++c)
    putf(80 + 4 * c, float(std::sqrt(srow[0][c] * srow[0][c] + srow[1][c] * srow[1][c] + srow[2][c] * srow[2][c])));
  return h;
}

}  // namespace

TEST(NiftiGeometry, SformIsConvertedFromRasToLps) {
  // 30 degrees about the superior axis, spacing 2, 3, 4 mm, origin (10, -20, 30) RAS.
  const double a = glm::radians(30.0), c = std::cos(a), s = std::sin(a);
  const double srow[3][4] = {{2 * c, -3 * s, 0, 10}, {2 * s, 3 * c, 0, -20}, {0, 0, 4, 30}};
  const std::string path = write_file("sform.nii", nifti_with_sform(srow, 0, 2));
  auto v = read_volume(path);
  fs::remove(path);
  ASSERT_TRUE(v.ok()) << v.error();
  const auto& g = v->geometry;
  // LPS = diag(-1, -1, 1) * RAS.
  EXPECT_NEAR(g.origin_mm.x, -10, 1e-4);
  EXPECT_NEAR(g.origin_mm.y, 20, 1e-4);
  EXPECT_NEAR(g.origin_mm.z, 30, 1e-4);
  EXPECT_NEAR(g.spacing_mm.x, 2, 1e-5);
  EXPECT_NEAR(g.spacing_mm.y, 3, 1e-5);
  EXPECT_NEAR(g.spacing_mm.z, 4, 1e-5);
  for (int col = 0; col < 3; ++col) {
    const double len = g.spacing_mm[col];
    EXPECT_NEAR(g.direction[col][0], -srow[0][col] / len, 1e-5) << "column " << col;
    EXPECT_NEAR(g.direction[col][1], -srow[1][col] / len, 1e-5) << "column " << col;
    EXPECT_NEAR(g.direction[col][2], srow[2][col] / len, 1e-5) << "column " << col;
  }
  // The voxel at index (1, 2, 1) lies at the sform's point, in LPS.
  const glm::dvec3 p = g.index_to_world({1, 2, 1});
  EXPECT_NEAR(p.x, -(srow[0][0] * 1 + srow[0][1] * 2 + srow[0][2] * 1 + srow[0][3]), 1e-4);
  EXPECT_NEAR(p.y, -(srow[1][0] * 1 + srow[1][1] * 2 + srow[1][2] * 1 + srow[1][3]), 1e-4);
  EXPECT_NEAR(p.z, srow[2][0] * 1 + srow[2][1] * 2 + srow[2][2] * 1 + srow[2][3], 1e-4);
}
