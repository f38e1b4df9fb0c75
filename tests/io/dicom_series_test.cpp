// DICOM series assembly against synthetic series of known geometry and voxels, and the real
// files shipped with Debian's python3-pydicom.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <cstring>
#include <iterator>
#include <random>

#include "dicom_test_writer.h"
#include "io/dicom_series.h"
#include "io/volume_io.h"
#include "scene/volume_bricks.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace rvx;
using rvx::test::SliceSpec;
using rvx::test::test_pixel;

namespace {

const std::string kPydicom = "/usr/lib/python3/dist-packages/pydicom/data/test_files";

// A fresh folder per test, removed afterwards.
struct TempDir : rvx::test::ScratchDir {
  TempDir() : ScratchDir("rvx_dicom") {}
};

// The stack the tests write: slice s at origin + s*dz*normal (+ shear), pixels test_pixel.
struct Stack {
  std::string series_uid = "1.2.826.0.1.3680043.9.7777.1";
  int columns = 5, rows = 6, slices = 4;
  glm::dvec3 origin{-12.5, 30.25, 101.0};
  glm::dvec3 row{1, 0, 0}, col{0, 1, 0};
  double column_spacing = 0.6, row_spacing = 0.8, dz = 1.25;
  glm::dvec3 shear_per_slice{0.0};  // in-plane drift (gantry tilt)
  double slope = 1.0, intercept = -1024.0;
  rvx::test::Syntax syntax = rvx::test::Syntax::explicit_le;
  std::string modality = "CT";
  int bits = 16;
  bool is_signed = true;
  int pixel_offset = 0;  // added to test_pixel (to push values past the int16 range)

  glm::dvec3 normal() const { return glm::cross(row, col); }
  glm::dvec3 position(int s) const { return origin + double(s) * dz * normal() + double(s) * shear_per_slice; }
  int stored(int i, int j, int s) const {
    const int v = test_pixel(i, j, s) + pixel_offset;
    return bits == 8 ? (v + 1000) % 256 : v;
  }
  SliceSpec spec(int s) const {
    SliceSpec p;
    p.series_uid = series_uid;
    p.modality = modality;
    p.instance_number = s + 1;
    p.rows = rows;
    p.columns = columns;
    p.position = position(s);
    p.row_cosine = row;
    p.column_cosine = col;
    p.row_spacing = row_spacing;
    p.column_spacing = column_spacing;
    p.slope = slope;
    p.intercept = intercept;
    p.syntax = syntax;
    p.bits_allocated = bits;
    p.is_signed = is_signed;
    for (int j = 0; j < rows; ++j)
      for (int i = 0; i < columns; ++i) p.pixels.push_back(stored(i, j, s));
    return p;
  }
  // Writes the slices in the given order under shuffled names.
  void write(const std::string& dir, std::vector<int> order = {}) const {
    if (order.empty())
      for (int s = 0; s < slices; ++s) order.push_back(s);
    std::mt19937 rng(42);
    std::vector<int> names(order.size());
    for (std::size_t i = 0; i < names.size(); ++i) names[i] = int(i);
    std::shuffle(names.begin(), names.end(), rng);
    for (std::size_t i = 0; i < order.size(); ++i)
      rvx::test::write_dicom(dir + "/" + series_uid.substr(series_uid.size() - 2) + "_img" + std::to_string(names[i]) + ".dcm",
                             spec(order[i]));
  }
  // World position of pixel (i, j) of slice s as the scanner states it.
  glm::dvec3 world(int i, int j, int s) const {
    return position(s) + double(i) * column_spacing * row + double(j) * row_spacing * col;
  }
  double value(int i, int j, int s) const { return stored(i, j, s) * slope + intercept; }
};

void expect_near(const glm::dvec3& a, const glm::dvec3& b, double tol, const char* what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tol) << what << " component " << c;
}

// Every voxel: the loaded volume puts the scanner's pixel at the scanner's position.
void expect_matches(const Volume& v, const Stack& st) {
  ASSERT_EQ(v.geometry.dims, glm::ivec3(st.columns, st.rows, st.slices));
  for (int s = 0; s < st.slices; ++s)
    for (int j = 0; j < st.rows; ++j)
      for (int i = 0; i < st.columns; ++i) {
        const glm::dvec3 idx = v.geometry.world_to_index(st.world(i, j, s));
        const glm::ivec3 r(std::lround(idx.x), std::lround(idx.y), std::lround(idx.z));
        ASSERT_NEAR(idx.x, r.x, 1e-4);
        ASSERT_NEAR(idx.y, r.y, 1e-4);
        ASSERT_NEAR(idx.z, r.z, 1e-4);
        ASSERT_EQ(v.value(r.x, r.y, r.z), st.value(i, j, s)) << "pixel " << i << "," << j << " of slice " << s;
      }
}

Volume load_ok(const std::string& path, const std::string& series = {}) {
  auto v = read_volume(path, series);
  EXPECT_TRUE(v.ok()) << (v.ok() ? "" : v.error());
  if (!v.ok()) return {};
  test::expect_bricks_as_rebuilt(*v);  // bricks built while loading
  return std::move(v.value());
}

std::string load_error(const std::string& path, const std::string& series = {}) {
  auto v = read_volume(path, series);
  EXPECT_FALSE(v.ok());
  return v.ok() ? std::string() : v.error();
}

glm::dvec3 rotate(const glm::dvec3& v, double ax_deg, double ay_deg) {
  const double a = glm::radians(ax_deg), b = glm::radians(ay_deg);
  const glm::dvec3 x(v.x, v.y * std::cos(a) - v.z * std::sin(a), v.y * std::sin(a) + v.z * std::cos(a));
  return {x.x * std::cos(b) + x.z * std::sin(b), x.y, -x.x * std::sin(b) + x.z * std::cos(b)};
}

}  // namespace

TEST(DicomSeries, AxialShuffledFilesGiveExactGeometryAndHu) {
  TempDir dir;
  Stack st;
  st.write(dir.str(), {2, 0, 3, 1});
  const Volume v = load_ok(dir.str());
  EXPECT_EQ(v.modality, "CT");
  EXPECT_STREQ(v.datatype_name(), "int16");  // HU stay 16-bit
  expect_near(v.geometry.spacing_mm, {0.6, 0.8, 1.25}, 1e-6, "spacing");
  expect_near(v.geometry.origin_mm, st.origin, 1e-6, "origin");
  EXPECT_EQ(v.geometry.direction, glm::dmat3(1.0));
  EXPECT_EQ(v.value(0, 0, 0), test_pixel(0, 0, 0) - 1024.0);
  EXPECT_EQ(v.value(4, 5, 3), test_pixel(4, 5, 3) - 1024.0);
  expect_matches(v, st);
}

TEST(DicomSeries, ReversedOrderStackStartsAtTheLowestPosition) {
  TempDir dir;
  Stack st;
  st.dz = -2.0;  // slices written head to feet: instance 1 is the highest position
  st.write(dir.str());
  const Volume v = load_ok(dir.str());
  // Sorted along the normal (+z): the first voxel plane is the last written slice.
  expect_near(v.geometry.origin_mm, st.position(st.slices - 1), 1e-6, "origin");
  EXPECT_NEAR(v.geometry.spacing_mm.z, 2.0, 1e-6);
  expect_near(v.geometry.direction[2], {0, 0, 1}, 1e-12, "normal");
  EXPECT_EQ(v.value(1, 2, 0), st.value(1, 2, st.slices - 1));
  Stack forward = st;  // same slices seen in ascending order
  expect_matches(v, forward);
}

struct Orientation {
  const char* name;
  glm::dvec3 row, col, normal;
};

class DicomOrientation : public testing::TestWithParam<Orientation> {};

TEST_P(DicomOrientation, DirectionFromImageOrientationPatient) {
  TempDir dir;
  Stack st;
  st.row = GetParam().row;
  st.col = GetParam().col;
  st.slices = 5;
  st.write(dir.str(), {4, 1, 3, 0, 2});
  const Volume v = load_ok(dir.str());
  expect_near(v.geometry.direction[0], st.row, 1e-6, "row");
  expect_near(v.geometry.direction[1], st.col, 1e-6, "column");
  expect_near(v.geometry.direction[2], GetParam().normal, 1e-6, "normal");
  expect_near(v.geometry.origin_mm, st.origin, 1e-5, "origin");
  EXPECT_NEAR(v.geometry.spacing_mm.z, st.dz, 1e-5);
  expect_matches(v, st);
}

INSTANTIATE_TEST_SUITE_P(
    Planes, DicomOrientation,
    testing::Values(Orientation{"axial", {1, 0, 0}, {0, 1, 0}, {0, 0, 1}},
                    Orientation{"sagittal", {0, 1, 0}, {0, 0, -1}, {-1, 0, 0}},
                    Orientation{"coronal", {1, 0, 0}, {0, 0, -1}, {0, 1, 0}},
                    Orientation{"oblique", rotate({1, 0, 0}, 20, 35), rotate({0, 1, 0}, 20, 35),
                                rotate({0, 0, 1}, 20, 35)}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(DicomSeries, SpacingComesFromPositionsNotSliceThickness) {
  TempDir dir;
  Stack st;
  for (int s = 0; s < st.slices; ++s) {
    auto p = st.spec(s);
    p.slice_thickness = 3.0;  // thick slices, overlapping reconstruction every 1.25 mm
    rvx::test::write_dicom(dir / ("s" + std::to_string(s) + ".dcm"), p);
  }
  auto scan = scan_dicom(dir.str());
  ASSERT_TRUE(scan.ok());
  ASSERT_EQ(scan->stacks.size(), 1u);
  EXPECT_NEAR(scan->stacks[0].geometry.spacing_mm.z, 1.25, 1e-6);
  ASSERT_FALSE(scan->stacks[0].notes.empty());
  EXPECT_NE(scan->stacks[0].notes[0].find("SliceThickness says 3"), std::string::npos);
}

TEST(DicomSeries, NonUniformSpacingIsRefused) {
  TempDir dir;
  Stack st;
  st.slices = 5;
  for (int s = 0; s < st.slices; ++s) {
    auto p = st.spec(s);
    p.position.z = st.origin.z + std::vector<double>{0, 1, 2, 3.5, 4.5}[std::size_t(s)];
    rvx::test::write_dicom(dir / ("s" + std::to_string(s) + ".dcm"), p);
  }
  // Refused only with strict spacing; the default resamples it (dicom_reader_test.cpp).
  auto v = read_dicom_volume(dir.str(), {}, nullptr, DicomOptions{true});
  ASSERT_FALSE(v.ok());
  const std::string why = v.error();
  EXPECT_NE(why.find("non-uniform slice spacing"), std::string::npos) << why;
  EXPECT_NE(why.find("1.5 mm"), std::string::npos) << why;
}

TEST(DicomSeries, MissingSliceIsRefused) {
  TempDir dir;
  Stack st;
  st.slices = 6;
  st.write(dir.str(), {0, 1, 3, 4, 5});  // slice 2 lost
  const std::string why = load_error(dir.str());
  EXPECT_NE(why.find("missing slices: 1 slice(s) missing"), std::string::npos) << why;
}

TEST(DicomSeries, DuplicatePositionsAreRefused) {
  TempDir dir;
  Stack st;
  st.write(dir.str());
  auto p = st.spec(1);
  p.instance_number = 99;  // another image (new SOP instance) at slice 1's position
  rvx::test::write_dicom(dir / "echo2.dcm", p);
  const std::string why = load_error(dir.str());
  EXPECT_NE(why.find("duplicate slice positions: 2 images"), std::string::npos) << why;
}

TEST(DicomSeries, IdenticalCopyOfAFileIsIgnored) {
  TempDir dir;
  Stack st;
  st.write(dir.str());
  fs::create_directory(dir / "copy");
  rvx::test::write_dicom(dir / "copy/again.dcm", st.spec(2));  // same SOP instance UID
  auto scan = scan_dicom(dir.str());
  ASSERT_TRUE(scan.ok());
  ASSERT_EQ(scan->stacks.size(), 1u);
  EXPECT_EQ(scan->stacks[0].file_count, 5u);
  EXPECT_EQ(scan->stacks[0].slices.size(), 4u);
  expect_matches(load_ok(dir.str()), st);
}

TEST(DicomSeries, TwoSeriesInOneFolderNeedASeriesChoice) {
  TempDir dir;
  Stack a, b;
  b.series_uid = "1.2.826.0.1.3680043.9.7777.2";
  b.columns = 7;
  b.slices = 3;
  b.origin = {5, 6, 7};
  b.row = {0, 1, 0};
  b.col = {0, 0, -1};
  a.write(dir.str());
  b.write(dir.str());
  auto scan = scan_dicom(dir.str());
  ASSERT_TRUE(scan.ok());
  ASSERT_EQ(scan->stacks.size(), 2u);
  const std::string why = load_error(dir.str());
  // io names the field; the command line its flag (DicomCli tests).
  EXPECT_NE(why.find("2 series; choose one with series_uid"), std::string::npos) << why;
  EXPECT_NE(why.find(a.series_uid), std::string::npos);
  EXPECT_NE(why.find(b.series_uid), std::string::npos);
  expect_matches(load_ok(dir.str(), a.series_uid), a);
  expect_matches(load_ok(dir.str(), b.series_uid), b);
  EXPECT_NE(load_error(dir.str(), "1.2.3").find("no series '1.2.3'"), std::string::npos);
}

TEST(DicomSeries, GantryTiltIsResampledOntoTheNormal) {
  TempDir dir;
  Stack st;
  st.row_spacing = 1.0;
  st.dz = 2.0;
  st.shear_per_slice = {0, 1.0, 0};  // one row per slice: tan(tilt) = 1/2
  st.write(dir.str());
  auto scan = scan_dicom(dir.str());
  ASSERT_TRUE(scan.ok());
  const DicomStack& s = scan->stacks.at(0);
  ASSERT_TRUE(s.loadable()) << s.problem;
  EXPECT_NEAR(s.tilt_deg, std::atan(0.5) * 180.0 / M_PI, 1e-6);
  ASSERT_FALSE(s.notes.empty());
  EXPECT_NE(s.notes[0].find("gantry tilt 26.57 deg"), std::string::npos) << s.notes[0];
  auto v = load_dicom_stack(s);
  ASSERT_TRUE(v.ok()) << v.error();
  // The grid grows by the total drift (3 rows) and its third axis is the normal.
  EXPECT_EQ(v->geometry.dims, glm::ivec3(5, 6 + 3, 4));
  expect_near(v->geometry.direction[2], {0, 0, 1}, 1e-12, "normal");
  EXPECT_NEAR(v->geometry.spacing_mm.z, 2.0, 1e-6);
  // Every scanner pixel sits at its stated position in the resampled grid, unchanged.
  for (int k = 0; k < st.slices; ++k)
    for (int j = 0; j < st.rows; ++j)
      for (int i = 0; i < st.columns; ++i) {
        const glm::dvec3 idx = v->geometry.world_to_index(st.world(i, j, k));
        const glm::ivec3 r(std::lround(idx.x), std::lround(idx.y), std::lround(idx.z));
        ASSERT_NEAR(glm::length(idx - glm::dvec3(r)), 0.0, 1e-4);
        ASSERT_EQ(v->value(r.x, r.y, r.z), st.value(i, j, k));
      }
  // Outside the acquired slice: air.
  EXPECT_EQ(v->value(0, 0, 3), -1024.0);
}

TEST(DicomSeries, PositionsOffALineAreRefused) {
  TempDir dir;
  Stack st;
  st.slices = 4;
  for (int s = 0; s < st.slices; ++s) {
    auto p = st.spec(s);
    if (s == 2) p.position.x += 3.0;  // one slice shifted sideways: not a tilt
    rvx::test::write_dicom(dir / ("s" + std::to_string(s) + ".dcm"), p);
  }
  EXPECT_NE(load_error(dir.str()).find("do not lie on a straight line"), std::string::npos);
}

TEST(DicomSeries, LocalizerIsListedButTheAxialStackLoads) {
  TempDir dir;
  Stack st;
  st.write(dir.str());
  auto loc = st.spec(0);
  loc.image_type = "ORIGINAL\\PRIMARY\\LOCALIZER";
  loc.sop_uid = st.series_uid + ".500";
  loc.row_cosine = {0, 1, 0};
  loc.column_cosine = {0, 0, -1};
  rvx::test::write_dicom(dir / "scout.dcm", loc);
  auto scan = scan_dicom(dir.str());
  ASSERT_TRUE(scan.ok());
  ASSERT_EQ(scan->stacks.size(), 2u);
  int localizers = 0;
  for (const auto& s : scan->stacks)
    if (s.localizer) {
      ++localizers;
      EXPECT_EQ(s.id, st.series_uid + "#2");
      EXPECT_NE(s.problem.find("localizer"), std::string::npos);
    }
  EXPECT_EQ(localizers, 1);
  expect_matches(load_ok(dir.str()), st);               // the only volume
  expect_matches(load_ok(dir.str(), st.series_uid), st);  // the UID names its only volume stack
}

TEST(DicomSeries, MixedImageSizesSplitIntoStacks) {
  TempDir dir;
  Stack big, small;
  small.columns = 3;
  small.rows = 3;
  small.slices = 2;
  small.origin = {0, 0, -50};
  big.write(dir.str());
  for (int s = 0; s < small.slices; ++s) {
    auto p = small.spec(s);
    p.instance_number = 100 + s;
    rvx::test::write_dicom(dir / ("small" + std::to_string(s) + ".dcm"), p);
  }
  auto scan = scan_dicom(dir.str());
  ASSERT_TRUE(scan.ok());
  ASSERT_EQ(scan->stacks.size(), 2u);
  const std::string why = load_error(dir.str(), big.series_uid);
  EXPECT_NE(why.find("holds several stacks"), std::string::npos) << why;
  expect_matches(load_ok(dir.str(), big.series_uid + "#1"), big);  // more slices: #1
  Volume v = load_ok(dir.str(), big.series_uid + "#2");
  EXPECT_EQ(v.geometry.dims, glm::ivec3(3, 3, 2));
}

TEST(DicomSeries, TransferSyntaxesDecodeVoxelExact) {
  using rvx::test::Syntax;
  for (Syntax syntax : {Syntax::implicit_le, Syntax::explicit_be, Syntax::deflated, Syntax::rle, Syntax::jpeg_lossless,
                        Syntax::jpeg_ls_lossless}) {
    TempDir dir;
    Stack st;
    st.syntax = syntax;
    st.write(dir.str());
    SCOPED_TRACE(int(syntax));
    expect_matches(load_ok(dir.str()), st);
  }
}

TEST(DicomSeries, JpegBaselineDecodesCloseToTheOriginal) {
  TempDir dir;
  Stack st;
  st.bits = 8;
  st.is_signed = false;
  st.slope = 1.0;
  st.intercept = 0.0;
  st.columns = st.rows = 16;
  st.syntax = rvx::test::Syntax::jpeg_baseline;
  st.write(dir.str());
  const Volume v = load_ok(dir.str());
  ASSERT_EQ(v.geometry.dims, glm::ivec3(16, 16, 4));
  // Lossy (DCMTK's encoder may also rewrite RescaleSlope/Intercept to keep the values): the decoded image is close, not equal (this pattern is hard for JPEG).
  double err = 0.0;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) err += std::abs(v.value(i, j, k) - st.value(i, j, k));
  EXPECT_LT(err / (16 * 16 * 4), 40.0);
}

TEST(DicomSeries, NonIntegralRescaleGivesFloat) {
  TempDir dir;
  Stack st;
  st.modality = "PT";
  st.slope = 0.25;
  st.intercept = 0.5;
  st.write(dir.str());
  const Volume v = load_ok(dir.str());
  EXPECT_STREQ(v.datatype_name(), "float32");
  expect_matches(v, st);
}

TEST(DicomSeries, ValuesBeyondInt16FallBackToFloat) {
  TempDir dir;
  Stack st;
  st.slope = 40.0;  // integral, but -1000 * 40 < -32768
  st.intercept = 0.0;
  st.write(dir.str());
  const Volume v = load_ok(dir.str());
  EXPECT_STREQ(v.datatype_name(), "float32");
  expect_matches(v, st);
}

TEST(DicomSeries, PositiveValuesBeyondInt16StayUint16) {
  TempDir dir;
  Stack st;
  st.intercept = 34000.0;  // all values in 33000..36000
  st.write(dir.str());
  const Volume v = load_ok(dir.str());
  EXPECT_STREQ(v.datatype_name(), "uint16");
  expect_matches(v, st);
}

TEST(DicomSeries, UnsignedEightBitStaysUint8) {
  TempDir dir;
  Stack st;
  st.bits = 8;
  st.is_signed = false;
  st.intercept = 0.0;
  st.modality = "MR";
  st.write(dir.str());
  const Volume v = load_ok(dir.str());
  EXPECT_STREQ(v.datatype_name(), "uint8");
  expect_matches(v, st);
}

TEST(DicomSeries, MultiFrameWithGridFrameOffsets) {
  TempDir dir;
  Stack st;
  st.modality = "RTDOSE";
  SliceSpec p = st.spec(0);
  p.frames = st.slices;
  p.pixels.clear();
  for (int s = 0; s < st.slices; ++s)
    for (int j = 0; j < st.rows; ++j)
      for (int i = 0; i < st.columns; ++i) p.pixels.push_back(st.stored(i, j, s));
  for (int s = 0; s < st.slices; ++s) p.grid_frame_offsets.push_back(s * st.dz);
  p.write_rescale = false;
  st.intercept = 0.0;
  rvx::test::write_dicom(dir / "dose.dcm", p);
  const Volume v = load_ok(dir / "dose.dcm");
  expect_matches(v, st);
}

TEST(DicomSeries, EnhancedMultiFrameWithPerFramePositions) {
  TempDir dir;
  Stack st;
  st.row = rotate({1, 0, 0}, 10, 0);
  st.col = rotate({0, 1, 0}, 10, 0);
  SliceSpec p = st.spec(0);
  p.frames = st.slices;
  p.pixels.clear();
  std::vector<int> order = {3, 0, 2, 1};  // frames stored out of position order
  for (int s : order) {
    p.frame_positions.push_back(st.position(s));
    for (int j = 0; j < st.rows; ++j)
      for (int i = 0; i < st.columns; ++i) p.pixels.push_back(st.stored(i, j, s));
  }
  rvx::test::write_dicom(dir / "enhanced.dcm", p);
  expect_matches(load_ok(dir / "enhanced.dcm"), st);
  // Same data JPEG-LS compressed: frames decoded one by one.
  p.syntax = rvx::test::Syntax::jpeg_ls_lossless;
  rvx::test::write_dicom(dir / "enhanced_jls.dcm", p);
  expect_matches(load_ok(dir / "enhanced_jls.dcm"), st);
}

TEST(DicomSeries, MultiFrameWithoutPositionsIsRefused) {
  TempDir dir;
  Stack st;
  SliceSpec p = st.spec(0);
  p.frames = 2;
  p.pixels.insert(p.pixels.end(), p.pixels.begin(), p.pixels.end());
  rvx::test::write_dicom(dir / "cine.dcm", p);
  const std::string why = load_error(dir / "cine.dcm");
  EXPECT_NE(why.find("cine.dcm: multi-frame file without per-frame positions"), std::string::npos) << why;
}

TEST(DicomSeries, BadFilesAreSkippedAndTheGoodSeriesStillLoads) {
  TempDir dir;
  Stack good;
  good.write(dir.str());
  std::ofstream(dir / "empty.dcm").close();
  std::ofstream(dir / "README.txt") << "scanner export notes\n";
  std::ofstream(dir / "DICOMDIR.bin", std::ios::binary) << std::string(300, '\x07');
  // A broken series next to the good one: truncated, no pixel data, no geometry.
  Stack bad;
  bad.series_uid = "1.2.826.0.1.3680043.9.7777.66";
  bad.columns = bad.rows = 32;
  bad.write(dir.str());
  {
    const std::string victim = dir / "66_img0.dcm";
    fs::resize_file(victim, fs::file_size(victim) - 700);
  }
  auto nopix = bad.spec(1);
  nopix.omit_pixels = true;
  rvx::test::write_dicom(dir / "66_img1.dcm", nopix);
  auto nopos = bad.spec(2);
  nopos.omit_position = true;
  rvx::test::write_dicom(dir / "66_img2.dcm", nopos);

  auto scan = scan_dicom(dir.str());
  ASSERT_TRUE(scan.ok());
  auto reason = [&](const std::string& name) {
    for (const auto& k : scan->skipped)
      if (fs::path(k.file).filename() == name) return k.reason;
    return std::string("(not skipped)");
  };
  EXPECT_EQ(reason("empty.dcm"), "file is empty");
  EXPECT_EQ(reason("README.txt"), "not a DICOM file");
  EXPECT_EQ(reason("DICOMDIR.bin"), "not a DICOM file");
  EXPECT_NE(reason("66_img0.dcm").find("truncated or damaged DICOM"), std::string::npos) << reason("66_img0.dcm");
  EXPECT_EQ(reason("66_img1.dcm"), "missing pixel data");
  EXPECT_NE(reason("66_img2.dcm").find("missing or invalid ImagePositionPatient"), std::string::npos);
  // The broken series is refused, naming a lost file; the good one loads exactly.
  const std::string why = load_error(dir.str(), bad.series_uid);
  EXPECT_NE(why.find("3 file(s) of this series could not be used"), std::string::npos) << why;
  expect_matches(load_ok(dir.str(), good.series_uid), good);
}

TEST(DicomSeries, MissingOrientationIsReportedWithTheFileName) {
  TempDir dir;
  Stack st;
  auto p = st.spec(0);
  p.omit_orientation = true;
  rvx::test::write_dicom(dir / "flat.dcm", p);
  const std::string why = load_error(dir / "flat.dcm");
  EXPECT_EQ(why, dir / "flat.dcm" + ": missing or invalid ImageOrientationPatient (cannot place it in patient space)");
}

TEST(DicomSeries, EmptyFolderAndMissingPath) {
  TempDir dir;
  EXPECT_EQ(load_error(dir.str()), dir.str() + ": no DICOM image series found");
  EXPECT_NE(load_error(dir / "nope").find("not found"), std::string::npos);
}

TEST(DicomSeries, ProgressIsReportedAndLoadsCanBeCancelled) {
  TempDir dir;
  Stack st;
  st.slices = 6;
  st.write(dir.str());
  std::vector<double> reading;
  LoadControl control;
  control.progress = [&](double f, const std::string& stage) {
    if (stage == "reading slices") reading.push_back(f);
  };
  auto v = read_volume(dir.str(), {}, &control);
  ASSERT_TRUE(v.ok()) << v.error();
  ASSERT_EQ(reading.size(), 6u);
  EXPECT_TRUE(std::is_sorted(reading.begin(), reading.end()));
  EXPECT_DOUBLE_EQ(reading.back(), 1.0);

  std::atomic<bool> cancel{false};
  int calls = 0;
  control.cancel = &cancel;
  control.progress = [&](double, const std::string& stage) {
    if (stage == "reading slices" && ++calls == 2) cancel = true;
  };
  auto stopped = read_volume(dir.str(), {}, &control);
  ASSERT_FALSE(stopped.ok());
  EXPECT_NE(stopped.error().find("loading cancelled"), std::string::npos);
  EXPECT_EQ(calls, 2);
}

// --- the pydicom corpus ---

// The pixels of an explicit-VR little-endian file read without DCMTK: the bytes after the
// (7FE0,0010) OW element header, an independent reading of the same image.
std::vector<std::int16_t> raw_pixels(const std::string& file, std::size_t count) {
  std::ifstream in(kPydicom + "/" + file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string tag("\xE0\x7F\x10\x00OW\0\0", 8);
  const auto at = bytes.rfind(tag);
  std::vector<std::int16_t> px(count);
  if (at == std::string::npos || at + 12 + 2 * count > bytes.size()) return {};
  std::memcpy(px.data(), bytes.data() + at + 12, 2 * count);
  return px;
}

TEST(DicomCorpus, MrSmallInEveryLosslessSyntaxMatchesTheRawPixels) {
  const auto raw = raw_pixels("MR_small.dcm", 64 * 64);
  ASSERT_EQ(raw.size(), 4096u);
  ASSERT_EQ(raw[0], 905);  // first pixels as pydicom reads them
  for (const char* name : {"MR_small.dcm", "MR_small_implicit.dcm", "MR_small_bigendian.dcm", "MR_small_expb.dcm",
                           "MR_small_RLE.dcm", "MR_small_jpeg_ls_lossless.dcm", "MR_small_padded.dcm"}) {
    SCOPED_TRACE(name);
    const Volume v = load_ok(kPydicom + "/" + name);
    ASSERT_EQ(v.geometry.dims, glm::ivec3(64, 64, 1));
    EXPECT_EQ(v.modality, "MR");
    std::size_t diff = 0;
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) diff += v.value(i, j, 0) != raw[std::size_t(j * 64 + i)];
    EXPECT_EQ(diff, 0u);
  }
}

TEST(DicomCorpus, CtSmallIsInHounsfieldUnits) {
  const auto raw = raw_pixels("CT_small.dcm", 128 * 128);
  ASSERT_EQ(raw.size(), 128u * 128u);
  ASSERT_EQ(raw[0], 175);  // first pixel as pydicom reads it
  const Volume v = load_ok(kPydicom + "/CT_small.dcm");
  ASSERT_EQ(v.geometry.dims, glm::ivec3(128, 128, 1));
  EXPECT_STREQ(v.datatype_name(), "int16");
  EXPECT_EQ(v.value(0, 0, 0), raw[0] - 1024.0);  // RescaleIntercept -1024
  EXPECT_EQ(v.value(127, 127, 0), raw[128 * 128 - 1] - 1024.0);
  EXPECT_NEAR(v.geometry.spacing_mm.x, 0.661468, 1e-6);
  EXPECT_NEAR(v.geometry.origin_mm.x, -158.135803, 1e-6);
}

TEST(DicomCorpus, BrokenFilesGiveOneClearError) {
  const auto err = [](const std::string& name) { return load_error(kPydicom + "/" + name); };
  EXPECT_NE(err("MR_truncated.dcm").find("MR_truncated.dcm: truncated or damaged DICOM"), std::string::npos);
  EXPECT_NE(err("badVR.dcm").find("badVR.dcm: invalid value '1A' for NumberOfFrames"), std::string::npos)
      << err("badVR.dcm");
  EXPECT_NE(err("no_meta.dcm").find("no_meta.dcm: not a DICOM file"), std::string::npos);
  EXPECT_NE(err("SC_rgb_rle.dcm").find("colour image"), std::string::npos);
}

TEST(DicomCorpus, RtDoseMultiFrame) {
  const Volume v = load_ok(kPydicom + "/rtdose.dcm");
  EXPECT_EQ(v.geometry.dims, glm::ivec3(10, 10, 15));
  EXPECT_NEAR(v.geometry.spacing_mm.z, 5.0, 1e-9);  // GridFrameOffsetVector 0, 5, 10, ...
  EXPECT_STREQ(v.datatype_name(), "float32");        // DoseGridScaling 1e-6
}

TEST(DicomCorpus, WholeCorpusFolderScansWithoutCrashing) {
  auto scan = scan_dicom(kPydicom);
  ASSERT_TRUE(scan.ok());
  EXPECT_GT(scan->stacks.size(), 5u);
  EXPECT_GT(scan->skipped.size(), 5u);
  for (const auto& s : scan->stacks)
    if (s.loadable() && s.modality != "RTDOSE") {
      EXPECT_TRUE(load_dicom_stack(s).ok()) << s.id;
    }
}

TEST(DicomSeries, CoarselyRoundedPositionsStillLoadWithANote) {
  TempDir dir;
  Stack st;
  st.dz = 0.625;
  st.slices = 6;
  for (int s = 0; s < st.slices; ++s) {
    auto p = st.spec(s);
    p.position.z = std::round(p.position.z * 10.0) / 10.0;  // "101.6" instead of 101.625
    rvx::test::write_dicom(dir / ("s" + std::to_string(s) + ".dcm"), p);
  }
  auto scan = scan_dicom(dir.str());
  ASSERT_TRUE(scan.ok());
  const auto& s = scan->stacks.at(0);
  ASSERT_TRUE(s.loadable()) << s.problem;
  EXPECT_NEAR(s.geometry.spacing_mm.z, (std::round((101.0 + 5 * 0.625) * 10) / 10 - 101.0) / 5, 1e-9);
  bool noted = false;
  for (const auto& n : s.notes) noted = noted || n.find("deviate up to") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(DicomSeries, SlowDriftIsRefused) {
  TempDir dir;
  Stack st;
  st.slices = 12;
  for (int s = 0; s < st.slices; ++s) {
    auto p = st.spec(s);
    p.position.z = st.origin.z + s * 1.0 + (s > 5 ? (s - 5) * 0.08 : 0.0);  // gaps 1.0 then 1.08
    rvx::test::write_dicom(dir / ("s" + std::to_string(s) + ".dcm"), p);
  }
  auto v = read_dicom_volume(dir.str(), {}, nullptr, DicomOptions{true});
  ASSERT_FALSE(v.ok());
  const std::string why = v.error();
  EXPECT_NE(why.find("non-uniform slice spacing"), std::string::npos) << why;
}

TEST(DicomSeries, SameSopInstanceAtTwoPositionsIsRefused) {
  TempDir dir;
  Stack st;
  st.write(dir.str());
  auto p = st.spec(1);
  p.sop_uid = st.series_uid + ".3";  // slice 2's identity, slice 1's position
  p.position.z += 0.3;
  rvx::test::write_dicom(dir / "clash.dcm", p);
  const std::string why = load_error(dir.str());
  EXPECT_NE(why.find("at different positions"), std::string::npos) << why;
}
