// DICOM cases from the robustness review: variable slice spacing (resampled, or refused with
// strict spacing), implausible geometry, conflicting duplicates, unreadable rescale values,
// Latin-1 text, VR UN, JPEG 2000, Siemens mosaics and a truncated file inside a series.
#include <gtest/gtest.h>
#include <unistd.h>

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "dicom_test_writer.h"
#include "io/dicom_series.h"
#include "io/volume_io.h"

namespace fs = std::filesystem;
using namespace rvx;
using rvx::test::SliceSpec;
using rvx::test::test_pixel;

namespace {

const std::string kPydicom = "/usr/lib/python3/dist-packages/pydicom/data/test_files";

class Dir {
 public:
  Dir() : path_(fs::temp_directory_path() / ("rvx_dcmread_" + std::to_string(getpid()) + "_" +
                                              testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Dir() { fs::remove_all(path_); }
  std::string operator/(const std::string& n) const { return (path_ / n).string(); }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

SliceSpec slice(int s, double z, glm::dvec3 shift = glm::dvec3(0.0)) {
  SliceSpec p;
  p.instance_number = s + 1;
  p.position = glm::dvec3(-5.0, 7.0, 20.0 + z) + shift;
  p.intercept = -1024.0;
  for (int j = 0; j < p.rows; ++j)
    for (int i = 0; i < p.columns; ++i) p.pixels.push_back(test_pixel(i, j, s));
  return p;
}

// Loads, changes and saves a test file (for values the writer does not produce).
void edit(const std::string& path, const std::function<void(DcmDataset*)>& change) {
  DcmFileFormat ff;
  ASSERT_TRUE(ff.loadFile(path.c_str()).good());
  change(ff.getDataset());
  ASSERT_TRUE(ff.saveFile(path.c_str(), EXS_LittleEndianExplicit).good());
}

std::string problem(const std::string& dir) {
  auto v = read_volume(dir);
  return v.ok() ? "(loaded)" : v.error();
}

}  // namespace

TEST(DicomReader, VariableSpacingIsResampledOntoTheSmallestGap) {
  Dir d;
  const std::vector<double> z = {0, 1, 2, 3.5, 4.5};
  for (int s = 0; s < 5; ++s) rvx::test::write_dicom(d / ("s" + std::to_string(s) + ".dcm"), slice(s, z[std::size_t(s)]));
  auto scan = scan_dicom(d.str());
  ASSERT_TRUE(scan.ok());
  ASSERT_EQ(scan->stacks.size(), 1u);
  const DicomStack& st = scan->stacks[0];
  ASSERT_TRUE(st.loadable()) << st.problem;
  ASSERT_FALSE(st.notes.empty());
  EXPECT_NE(st.notes.back().find("variable slice spacing (gaps from 1 to 1.5 mm"), std::string::npos) << st.notes.back();
  // Span 4.5 mm at no more than the smallest gap (1 mm): 6 slices 0.9 mm apart.
  auto v = load_dicom_stack(st);
  ASSERT_TRUE(v.ok()) << v.error();
  ASSERT_EQ(v->geometry.dims, glm::ivec3(5, 6, 6));
  EXPECT_NEAR(v->geometry.spacing_mm.z, 0.9, 1e-9);
  for (int k = 0; k < 6; ++k) {
    const double zk = 0.9 * k;
    std::size_t a = 0;
    while (a + 2 < z.size() && z[a + 1] <= zk) ++a;
    const double t = (zk - z[a]) / (z[a + 1] - z[a]);
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 5; ++i) {
        const double want = (1 - t) * test_pixel(i, j, int(a)) + t * test_pixel(i, j, int(a + 1)) - 1024.0;
        ASSERT_EQ(v->value(i, j, k), std::round(want)) << i << "," << j << "," << k;
      }
  }
  // Strict spacing keeps the refusal, with the gaps named.
  auto strict = read_dicom_volume(d.str(), {}, nullptr, DicomOptions{true});
  ASSERT_FALSE(strict.ok());
  EXPECT_NE(strict.error().find("non-uniform slice spacing: gaps from 1 to 1.5 mm"), std::string::npos) << strict.error();
}

TEST(DicomReader, TiltedStackWithVariableSpacingLoads) {
  Dir d;
  // A GE-style head CT: gantry tilt and irregular gaps; over the 9 mm the in-plane shift is one
  // row (0.8 mm), so the last slice lands on the grid too.
  const double kShift = 0.8 / 9.0;
  const std::vector<double> z = {0, 1.1, 2.2, 5.0, 6.1, 9.0};
  for (int s = 0; s < 6; ++s)
    rvx::test::write_dicom(d / ("s" + std::to_string(s) + ".dcm"), slice(s, z[std::size_t(s)], {0, kShift * z[std::size_t(s)], 0}));
  auto scan = scan_dicom(d.str());
  ASSERT_TRUE(scan.ok());
  const DicomStack& st = scan->stacks.at(0);
  ASSERT_TRUE(st.loadable()) << st.problem;
  EXPECT_TRUE(st.resampled);
  EXPECT_NEAR(st.tilt_deg, std::atan(kShift) * 180 / M_PI, 1e-3);
  auto v = load_dicom_stack(st);
  ASSERT_TRUE(v.ok()) << v.error();
  // The first and last output slices sit on input slices: the scanner's pixels at the
  // scanner's positions.
  for (const int s : {0, 5})
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 5; ++i) {
        const SliceSpec p = slice(s, z[std::size_t(s)], {0, kShift * z[std::size_t(s)], 0});
        const glm::dvec3 world = p.position + double(i) * p.column_spacing * p.row_cosine + double(j) * p.row_spacing * p.column_cosine;
        const glm::dvec3 idx = v->geometry.world_to_index(world);
        const glm::ivec3 r(std::lround(idx.x), std::lround(idx.y), std::lround(idx.z));
        ASSERT_NEAR(idx.x, r.x, 1e-6);
        ASSERT_NEAR(idx.y, r.y, 1e-6);
        ASSERT_NEAR(idx.z, r.z, 1e-6);
        ASSERT_EQ(v->value(r.x, r.y, r.z), test_pixel(i, j, s) - 1024.0) << i << "," << j << " of slice " << s;
      }
}

TEST(DicomReader, ImplausibleGeometryIsRefused) {
  {
    Dir d;  // 1000 mm in-plane per 1 mm slice: not a gantry tilt
    for (int s = 0; s < 4; ++s) rvx::test::write_dicom(d / ("s" + std::to_string(s) + ".dcm"), slice(s, s * 1.0, {1000.0 * s, 0, 0}));
    const std::string why = problem(d.str());
    EXPECT_NE(why.find("slice positions shift 1000 mm in-plane per slice (as a gantry tilt of 89.94 deg"), std::string::npos) << why;
  }
  {
    Dir d;
    SliceSpec p = slice(0, 0);
    p.row_spacing = 1e30;
    rvx::test::write_dicom(d / "a.dcm", p);
    EXPECT_EQ(problem(d / "a.dcm"), d / "a.dcm" + ": implausible PixelSpacing 1e+30\\0.6 mm");
  }
  {
    Dir d;
    SliceSpec p = slice(0, 0);
    rvx::test::write_dicom(d / "a.dcm", p);
    edit(d / "a.dcm", [](DcmDataset* ds) { ds->putAndInsertString(DCM_ImagePositionPatient, "1e300\\0\\0"); });
    EXPECT_EQ(problem(d / "a.dcm"), d / "a.dcm" + ": implausible ImagePositionPatient (beyond 1 km)");
  }
}

TEST(DicomReader, HugeFramesAreRefusedBeforeDecoding) {
  Dir d;
  SliceSpec p = slice(0, 0);
  p.omit_pixels = true;
  rvx::test::write_dicom(d / "a.dcm", p);
  edit(d / "a.dcm", [](DcmDataset* ds) {
    ds->putAndInsertUint16(DCM_Rows, 40000);
    ds->putAndInsertUint16(DCM_Columns, 40000);
    const Uint8 px[4] = {1, 2, 3, 4};
    ds->putAndInsertUint8Array(DCM_PixelData, px, 4);
  });
  EXPECT_EQ(problem(d / "a.dcm"), d / "a.dcm" + ": implausible image size 40000x40000 (over 1 GiB per frame)");
}

TEST(DicomReader, UnreadableRescaleIsRefused) {
  for (const char* bad : {"abc", "nan", "0"}) {
    Dir d;
    rvx::test::write_dicom(d / "a.dcm", slice(0, 0));
    edit(d / "a.dcm", [&](DcmDataset* ds) { ds->putAndInsertString(DCM_RescaleSlope, bad); });
    const std::string why = problem(d / "a.dcm");
    if (std::string(bad) == "0") EXPECT_EQ(why, d / "a.dcm" + ": RescaleSlope is 0 (every voxel would be the intercept)");
    else EXPECT_EQ(why, d / "a.dcm" + ": unreadable RescaleSlope '" + bad + "'");
  }
}

TEST(DicomReader, SameSopInstanceWithDifferentPixelsIsRefused) {
  Dir d;
  for (int s = 0; s < 3; ++s) rvx::test::write_dicom(d / ("s" + std::to_string(s) + ".dcm"), slice(s, s));
  SliceSpec p = slice(1, 1);
  p.pixels[7] += 5;  // same SOP instance and position, one pixel differs
  rvx::test::write_dicom(d / "copy.dcm", p);
  const std::string why = problem(d.str());
  EXPECT_NE(why.find("with different pixel data"), std::string::npos) << why;
  // A copy that differs only in its attributes is still a copy.
  fs::remove(d / "copy.dcm");
  SliceSpec q = slice(1, 1);
  q.description = "exported again";
  rvx::test::write_dicom(d / "copy.dcm", q);
  auto scan = scan_dicom(d.str());
  ASSERT_TRUE(scan.ok());
  ASSERT_TRUE(scan->stacks.at(0).loadable()) << scan->stacks.at(0).problem;
  EXPECT_EQ(scan->stacks.at(0).notes.front(), "1 duplicate copies of the same images ignored");
}

TEST(DicomReader, TruncatedFileInASeriesIsNamed) {
  Dir d;
  for (int s = 0; s < 5; ++s) rvx::test::write_dicom(d / ("s" + std::to_string(s) + ".dcm"), slice(s, s));
  fs::resize_file(d / "s2.dcm", fs::file_size(d / "s2.dcm") - 20);
  const std::string why = problem(d.str());
  EXPECT_NE(why.find("1 file(s) of this series could not be used (" + d / "s2.dcm" + ": truncated or damaged DICOM ("),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("missing slices"), std::string::npos) << why;
}

TEST(DicomReader, Latin1DescriptionBecomesUtf8) {
  Dir d;
  SliceSpec p = slice(0, 0);
  p.description = "Sch\xe4" "del";
  rvx::test::write_dicom(d / "a.dcm", p);
  auto scan = scan_dicom(d.str());
  ASSERT_TRUE(scan.ok());
  EXPECT_EQ(scan->stacks.at(0).description, "Sch\xc3\xa4" "del");
}

TEST(DicomReader, TagsWithVrUnAreReadByTheirDictionaryVr) {
  if (!fs::exists(kPydicom)) GTEST_SKIP() << "python3-pydicom not installed";
  auto rle = read_volume(kPydicom + "/rtdose_rle.dcm");
  ASSERT_TRUE(rle.ok()) << rle.error();
  auto plain = read_volume(kPydicom + "/rtdose.dcm");
  ASSERT_TRUE(plain.ok()) << plain.error();
  EXPECT_EQ(rle->geometry.dims, glm::ivec3(10, 10, 15));
  EXPECT_EQ(rle->geometry.origin_mm, plain->geometry.origin_mm);
  EXPECT_EQ(rle->voxels, plain->voxels);
}

TEST(DicomReader, Jpeg2000LosslessIsVoxelExact) {
  if (!fs::exists(kPydicom)) GTEST_SKIP() << "python3-pydicom not installed";
  auto j2k = read_volume(kPydicom + "/MR_small_jp2klossless.dcm");
  ASSERT_TRUE(j2k.ok()) << j2k.error();
  auto raw = read_volume(kPydicom + "/MR_small.dcm");
  ASSERT_TRUE(raw.ok()) << raw.error();
  EXPECT_EQ(j2k->geometry.dims, glm::ivec3(64, 64, 1));
  EXPECT_EQ(j2k->voxels, raw->voxels);
  // Lossy JPEG 2000 decodes too (its values are the codec's, not comparable bit for bit).
  auto lossy = read_volume(kPydicom + "/693_J2KI.dcm");
  ASSERT_TRUE(lossy.ok()) << lossy.error();
  EXPECT_EQ(lossy->geometry.dims, glm::ivec3(512, 512, 1));
}

namespace {

// A CSA2 ("SV10") header with the given string elements.
std::string csa_header(const std::vector<std::pair<std::string, std::vector<std::string>>>& tags) {
  std::string b = "SV10\4\3\2\1";
  auto i32 = [&](std::uint32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); };
  i32(std::uint32_t(tags.size()));
  i32(77);
  for (const auto& [name, values] : tags) {
    std::string n = name;
    n.resize(64, '\0');
    b += n;
    i32(std::uint32_t(values.size()));
    b.append("IS\0\0", 4);
    i32(6);
    i32(std::uint32_t(values.size()));
    i32(77);
    for (const auto& v : values) {
      const std::uint32_t len = std::uint32_t(v.size() + 1);
      i32(len), i32(len), i32(77), i32(len);
      std::string padded = v;
      padded.resize((len + 3) / 4 * 4, '\0');
      b += padded;
    }
  }
  return b;
}

}  // namespace

TEST(DicomReader, SiemensMosaicIsCutIntoSlices) {
  Dir d;
  // Three 4x3 slices in a 2x2 grid of tiles: an 8x6 mosaic (the fourth tile is empty).
  SliceSpec p;
  p.image_type = "ORIGINAL\\PRIMARY\\M\\ND\\MOSAIC";
  p.modality = "MR";
  p.columns = 8;
  p.rows = 6;
  p.position = {-100.0, -80.0, 12.0};
  p.intercept = 0.0;
  p.pixels.assign(48, 0);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) p.pixels[std::size_t((k / 2 * 3 + j) * 8 + k % 2 * 4 + i)] = test_pixel(i, j, k);
  rvx::test::write_dicom(d / "mosaic.dcm", p);
  const std::string csa = csa_header({{"NumberOfImagesInMosaic", {"3"}}, {"SliceNormalVector", {"0", "0", "1"}}});
  auto add_csa = [&](DcmDataset* ds) {
    ds->putAndInsertString(DcmTagKey(0x0029, 0x0010), "SIEMENS CSA HEADER");
    DcmTag tag(0x0029, 0x1010, EVR_OB);
    tag.setPrivateCreator("SIEMENS CSA HEADER");
    ds->putAndInsertUint8Array(tag, reinterpret_cast<const Uint8*>(csa.data()), unsigned(csa.size()));
    ds->putAndInsertString(DCM_SpacingBetweenSlices, "2.5");
  };
  // Without the CSA header it is refused, naming the mosaic; never a single 8x6 slice.
  EXPECT_EQ(problem(d / "mosaic.dcm"),
            d / "mosaic.dcm" + ": Siemens mosaic (ImageType MOSAIC) has no Siemens CSA image header: cannot cut it into slices");
  edit(d / "mosaic.dcm", add_csa);
  auto v = read_volume(d / "mosaic.dcm");
  ASSERT_TRUE(v.ok()) << v.error();
  ASSERT_EQ(v->geometry.dims, glm::ivec3(4, 3, 3));
  EXPECT_NEAR(v->geometry.spacing_mm.z, 2.5, 1e-9);
  // The mosaic's corner moved to the first tile's corner: half the size difference.
  EXPECT_NEAR(v->geometry.origin_mm.x, -100.0 + 0.6 * (8 - 4) / 2, 1e-9);
  EXPECT_NEAR(v->geometry.origin_mm.y, -80.0 + 0.8 * (6 - 3) / 2, 1e-9);
  EXPECT_NEAR(v->geometry.origin_mm.z, 12.0, 1e-9);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) ASSERT_EQ(v->value(i, j, k), test_pixel(i, j, k)) << i << "," << j << "," << k;
}
