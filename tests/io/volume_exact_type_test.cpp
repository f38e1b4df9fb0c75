// NIfTI volumes are kept in their cheapest exact type: integers with whole-number scaling (a
// dcm2niix CT: int16 with scl_inter = -1024) stay 16-bit, float files of whole numbers become
// 8- or 16-bit, and everything else stays float; the values are the scaled ones either way.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "io/volume_io.h"
#include "scene/volume_bricks.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace rvx {
namespace {

// A 5x4x3 NIfTI-1 file of `values` (element type T, NIfTI datatype code), with scaling.
template <class T>
std::string write_nifti(const std::string& name, std::int16_t datatype, const std::vector<T>& values, float slope,
                        float inter) {
  std::vector<char> h(352, 0);
  auto put32 = [&](int off, std::int32_t v) { std::memcpy(&h[std::size_t(off)], &v, 4); };
  auto put16 = [&](int off, std::int16_t v) { std::memcpy(&h[std::size_t(off)], &v, 2); };
  auto putf = [&](int off, float v) { std::memcpy(&h[std::size_t(off)], &v, 4); };
  put32(0, 348);
  put16(40, 3);
  put16(42, 5);
  put16(44, 4);
  put16(46, 3);
  for (int d = 3; d < 7; ++d) put16(42 + 2 * d, 1);
  put16(70, datatype);
  put16(72, std::int16_t(8 * sizeof(T)));
  for (int d = 0; d <= 3; ++d) putf(76 + 4 * d, 1.f);
  putf(108, 352.f);
  putf(112, slope);
  putf(116, inter);
  std::memcpy(&h[344], "n+1", 4);
  const char* bytes = reinterpret_cast<const char*>(values.data());
  h.insert(h.end(), bytes, bytes + values.size() * sizeof(T));
  const std::string path = (fs::temp_directory_path() / ("rvx_exact_" + std::to_string(getpid()) + "_" + name)).string();
  std::ofstream(path, std::ios::binary).write(h.data(), std::streamsize(h.size()));
  return path;
}

constexpr std::size_t kVoxels = 5 * 4 * 3;

template <class T>
std::vector<T> ramp(double first, double step) {
  std::vector<T> v(kVoxels);
  for (std::size_t i = 0; i < kVoxels; ++i) v[i] = T(first + step * double(i));
  return v;
}

// The reader's bricks (built while reading, converted with the voxels where the type changed):
// bit for bit those built from the volume's voxels, and the value range they give that of a
// scan of the voxels.
void expect_reader_bricks(const Volume& v) {
  test::expect_bricks_as_rebuilt(v);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const glm::ivec3 d = v.geometry.dims;
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i)
        if (std::isfinite(v.value(i, j, k))) lo = std::min(lo, v.value(i, j, k)), hi = std::max(hi, v.value(i, j, k));
  EXPECT_EQ(v.value_range(), std::make_pair(lo, hi));
}

// Reads the file, removes it, checks the type and that voxel i holds expected(i).
template <class F>
void expect_volume(const std::string& path, const char* type, F expected) {
  auto v = read_volume(path);
  fs::remove(path);
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_STREQ(v->datatype_name(), type);
  expect_reader_bricks(*v);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) {
        const std::size_t at = v->geometry.linear_index(i, j, k);
        ASSERT_EQ(v->value(i, j, k), expected(at)) << at;
      }
}

TEST(NiftiExactType, Dcm2niixCtWithInterceptStaysInt16InHounsfieldUnits) {
  // Stored 0..2950 (air to bone after -1024), as dcm2niix writes an unsigned CT.
  const auto raw = ramp<std::int16_t>(0.0, 50.0);
  expect_volume(write_nifti("ct.nii", 4, raw, 1.f, -1024.f), "int16",
                [&](std::size_t i) { return double(raw[i]) - 1024.0; });
}

TEST(NiftiExactType, WholeScalingBeyondInt16ButPositiveGivesUint16) {
  const auto raw = ramp<std::int16_t>(0.0, 100.0);  // 0..5900, times 2, plus 40000
  expect_volume(write_nifti("u16.nii", 4, raw, 2.f, 40000.f), "uint16",
                [&](std::size_t i) { return 2.0 * double(raw[i]) + 40000.0; });
}

TEST(NiftiExactType, FractionalOrOutOfRangeScalingStaysFloat) {
  const auto raw = ramp<std::int16_t>(-30.0, 7.0);
  expect_volume(write_nifti("frac.nii", 4, raw, 0.25f, 0.f), "float32",
                [&](std::size_t i) { return double(float(double(raw[i]) * 0.25)); });
  // Whole numbers, but from -60000 to 0: neither int16 nor uint16 holds them.
  expect_volume(write_nifti("wide.nii", 4, raw, 1000.f, -30000.f), "float32",
                [&](std::size_t i) { return double(float(double(raw[i]) * 1000.0 - 30000.0)); });
}

TEST(NiftiExactType, FloatFilesOfWholeNumbersTakeTheSmallestIntegerType) {
  const auto hu = ramp<float>(-1000.0, 37.0);
  expect_volume(write_nifti("hu.nii", 16, hu, 0.f, 0.f), "int16", [&](std::size_t i) { return double(hu[i]); });
  const auto mask = ramp<float>(0.0, 4.0);  // 0..236
  expect_volume(write_nifti("mask.nii", 16, mask, 0.f, 0.f), "uint8", [&](std::size_t i) { return double(mask[i]); });
  const auto big = ramp<float>(30000.0, 500.0);  // up to 59,500
  expect_volume(write_nifti("big.nii", 16, big, 0.f, 0.f), "uint16", [&](std::size_t i) { return double(big[i]); });
}

TEST(NiftiExactType, GenuinelyFloatVolumesStayFloat) {
  auto v = ramp<float>(-3.0, 0.5);
  expect_volume(write_nifti("half.nii", 16, v, 0.f, 0.f), "float32", [&](std::size_t i) { return double(v[i]); });
}

TEST(NiftiExactType, ReaderBuildsTheBricksOverManyChunks) {
  // 301x203x37 int16, 4.5 MB: the reader's 1 MB chunks end inside slices and inside slabs.
  Volume v;
  v.geometry.dims = {301, 203, 37};
  std::vector<std::int16_t> voxels(v.geometry.voxel_count());
  test::XorShift32 rng{77};
  for (auto& x : voxels) x = std::int16_t(std::int32_t(rng() % 4001) - 1024);
  v.voxels = voxels;
  const std::string path = (fs::temp_directory_path() / ("rvx_bricks_" + std::to_string(getpid()) + ".nii")).string();
  ASSERT_TRUE(write_volume_file(path, v).ok());
  auto r = read_volume(path);
  fs::remove(path);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_TRUE(std::get<std::vector<std::int16_t>>(r->voxels) == voxels);
  expect_reader_bricks(*r);
  // A copy has other voxels (another buffer): its bricks are not taken for them, and its range
  // is scanned (the same range).
  const Volume copy = *r;
  EXPECT_FALSE(copy.bricks->describe(copy));
  EXPECT_EQ(copy.value_range(), r->value_range());
}

}  // namespace
}  // namespace rvx
