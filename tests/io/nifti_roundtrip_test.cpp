// A NIfTI written from a DICOM series reads back with the same LPS geometry and voxels.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "dicom_test_writer.h"
#include "io/dicom_series.h"
#include "io/volume_io.h"

namespace fs = std::filesystem;
using namespace rvx;

TEST(NiftiRoundTrip, ObliqueCtSeriesSurvivesConversion) {
  const fs::path dir = fs::temp_directory_path() / ("rvx_nifti_rt_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // An oblique, anisotropic stack with sagittal-ish orientation: every axis flipped or mixed.
  const double a = glm::radians(25.0);
  const glm::dvec3 row(0.0, std::cos(a), std::sin(a)), col(0.0, std::sin(a), -std::cos(a));
  const glm::dvec3 n = glm::cross(row, col);
  for (int s = 0; s < 5; ++s) {
    test::SliceSpec p;
    p.instance_number = s + 1;
    p.rows = 7;
    p.columns = 9;
    p.row_cosine = row;
    p.column_cosine = col;
    p.row_spacing = 0.7;
    p.column_spacing = 0.45;
    p.position = glm::dvec3(40.0, -20.0, 88.0) + double(s) * 1.5 * n;
    p.intercept = -1024;
    for (int j = 0; j < p.rows; ++j)
      for (int i = 0; i < p.columns; ++i) p.pixels.push_back(test::test_pixel(i, j, s));
    test::write_dicom((dir / ("s" + std::to_string(s) + ".dcm")).string(), p);
  }
  auto dicom = read_volume(dir.string());
  ASSERT_TRUE(dicom.ok()) << dicom.error();
  for (const char* name : {"ct.nii.gz", "ct.nii", "ct.mha"}) {
    SCOPED_TRACE(name);
    const std::string out = (dir / name).string();
    ASSERT_TRUE(write_volume_file(out, *dicom).ok());
    auto back = read_volume(out);
    ASSERT_TRUE(back.ok()) << back.error();
    const auto &g = dicom->geometry, &h = back->geometry;
    EXPECT_EQ(h.dims, g.dims);
    for (int c = 0; c < 3; ++c) {
      // NIfTI keeps geometry in float32: equal to float precision.
      EXPECT_NEAR(h.spacing_mm[c], g.spacing_mm[c], 1e-5);
      EXPECT_NEAR(h.origin_mm[c], g.origin_mm[c], 1e-4);
      for (int r = 0; r < 3; ++r) EXPECT_NEAR(h.direction[c][r], g.direction[c][r], 1e-5);
    }
    EXPECT_STREQ(back->datatype_name(), "int16");
    EXPECT_TRUE(back->voxels == dicom->voxels);  // HU unchanged
    // The same patient point maps to the same voxel in both.
    const glm::dvec3 p = g.index_to_world({3, 4, 2});
    const glm::dvec3 q = h.world_to_index(p);
    EXPECT_NEAR(q.x, 3, 1e-4);
    EXPECT_NEAR(q.y, 4, 1e-4);
    EXPECT_NEAR(q.z, 2, 1e-4);
  }
  fs::remove_all(dir);
}
