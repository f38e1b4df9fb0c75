// NIfTI and MetaImage readers on the cases the robustness review found: non-finite orientation
// fields (ITK aborted), non-finite voxels (niftilib turned them into 0), multi-member gzip
// (refused as "0 uncompressed bytes"), a corrupt magic (read as Analyze, flipped), truncated
// MetaImage data (filled with zeros), a missing .raw, and the .mhd writer's temporary names.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "io/input_file.h"
#include "io/nifti_header.h"
#include "io/volume_io.h"

namespace fs = std::filesystem;
using namespace rvx;

namespace {

class Dir {
 public:
  Dir() : path_(fs::temp_directory_path() / ("rvx_volread_" + std::to_string(getpid()) + "_" +
                                              testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Dir() { fs::remove_all(path_); }
  std::string operator/(const std::string& n) const { return (path_ / n).string(); }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  fs::path path_;
};

// A 3x2x2 float32 NIfTI-1 file with the given voxels.
std::string float_nifti(const std::vector<float>& v) {
  std::string h(352, '\0');
  auto put32 = [&](int off, std::int32_t x) { std::memcpy(&h[std::size_t(off)], &x, 4); };
  auto put16 = [&](int off, std::int16_t x) { std::memcpy(&h[std::size_t(off)], &x, 2); };
  auto putf = [&](int off, float x) { std::memcpy(&h[std::size_t(off)], &x, 4); };
  put32(0, 348);
  put16(40, 3), put16(42, 3), put16(44, 2), put16(46, 2);
  for (int d = 4; d < 8; ++d) put16(40 + 2 * d, 1);
  put16(70, 16), put16(72, 32);
  for (int d = 0; d < 4; ++d) putf(76 + 4 * d, 1.f);
  putf(108, 352.f);
  std::memcpy(&h[344], "n+1", 4);
  h.append(reinterpret_cast<const char*>(v.data()), v.size() * 4);
  return h;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string gzip_member(const std::string& bytes) {
  // One gzip member (deflate + gzip header/trailer) of `bytes`.
  z_stream z{};
  deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, uLong(bytes.size())) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = uInt(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

const float kNan = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

}  // namespace

TEST(NiftiReader, NonFiniteOrientationIsRefusedBeforeItk) {
  Dir d;
  for (const float bad : {kNan, kInf}) {
    std::string b = float_nifti(std::vector<float>(12, 1.f));
    const std::int16_t code = 2;
    std::memcpy(&b[254], &code, 2);  // sform_code
    const float srow[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, bad, 0};
    std::memcpy(&b[280], srow, sizeof srow);
    write_bytes(d / "sform.nii", b);
    auto v = read_volume(d / "sform.nii");
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error(), d / "sform.nii" + ": invalid orientation: the sform (srow_x/y/z) holds " + (std::isnan(bad) ? "nan" : "inf"));
    std::string q = float_nifti(std::vector<float>(12, 1.f));
    const std::int16_t one = 1;
    std::memcpy(&q[252], &one, 2);  // qform_code
    std::memcpy(&q[260], &bad, 4);  // quatern_c
    write_bytes(d / "qform.nii", q);
    EXPECT_NE(read_volume(d / "qform.nii").error().find("invalid orientation: the qform"), std::string::npos);
  }
}

TEST(NiftiReader, NonFiniteVoxelsAreKeptAsTheyAre) {
  Dir d;
  const std::vector<float> v = {0.5f, kNan, kInf, -kInf, 3.4e38f, -3.4e38f, 7.f, 8.f, 9.f, 10.f, 11.f, 12.f};
  write_bytes(d / "nan.nii", float_nifti(v));
  write_bytes(d / "nan.nii.gz", gzip_member(float_nifti(v)));
  for (const std::string name : {"nan.nii", "nan.nii.gz"}) {
    auto vol = read_volume(d / name);
    ASSERT_TRUE(vol.ok()) << vol.error();
    const auto& got = std::get<std::vector<float>>(vol->voxels);
    ASSERT_EQ(got.size(), v.size());
    EXPECT_TRUE(std::isnan(got[1]));
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i != 1) { EXPECT_EQ(got[i], v[i]) << name << " voxel " << i; }
    }
  }
  // convert keeps them: NIfTI -> NIfTI, bit for bit.
  auto vol = read_volume(d / "nan.nii");
  ASSERT_TRUE(write_volume_file(d / "copy.nii.gz", *vol).ok());
  auto back = read_volume(d / "copy.nii.gz");
  ASSERT_TRUE(back.ok()) << back.error();
  const auto& b = std::get<std::vector<float>>(back->voxels);
  EXPECT_TRUE(std::isnan(b[1]));
  EXPECT_EQ(b[2], kInf);
  EXPECT_EQ(b[3], -kInf);
}

TEST(NiftiReader, MultiMemberAndBgzfGzipLoad) {
  Dir d;
  std::vector<float> v(12);
  for (int i = 0; i < 12; ++i) v[std::size_t(i)] = float(i) * 1.5f;
  const std::string raw = float_nifti(v);
  // Two members (as pigz or bgzip write), then BGZF's empty end-of-file member, whose size
  // field (0) the old check trusted.
  const std::string multi = gzip_member(raw.substr(0, 200)) + gzip_member(raw.substr(200)) + gzip_member("");
  write_bytes(d / "multi.nii.gz", multi);
  auto vol = read_volume(d / "multi.nii.gz");
  ASSERT_TRUE(vol.ok()) << vol.error();
  EXPECT_EQ(std::get<std::vector<float>>(vol->voxels), v);
}

TEST(NiftiReader, GzipTooSmallForItsClaimIsRefusedBeforeAllocating) {
  Dir d;
  // 2048^3 uint8 = 8 GiB claimed, a few hundred compressed bytes: deflate cannot expand 1032:1.
  std::string b = float_nifti({});
  const std::int16_t dims[3] = {2048, 2048, 2048}, u8 = 2, bits = 8;
  std::memcpy(&b[42], dims, 6);
  std::memcpy(&b[70], &u8, 2);
  std::memcpy(&b[72], &bits, 2);
  b += std::string(4096, '\0');
  const std::string gz = gzip_member(b);
  write_bytes(d / "bomb.nii.gz", gz);
  EXPECT_EQ(read_volume(d / "bomb.nii.gz").error(), d / "bomb.nii.gz" + ": file of " + std::to_string(gz.size()) +
                                                        " compressed bytes cannot hold the 8589934944 bytes the header needs (truncated or wrong dims)");
}

TEST(NiftiReader, CorruptMagicIsNotReadAsAnalyze) {
  Dir d;
  std::string b = float_nifti(std::vector<float>(12, 1.f));
  b[345] = 'X';
  write_bytes(d / "magic.nii", b);
  EXPECT_EQ(read_volume(d / "magic.nii").error(),
            d / "magic.nii" + ": not a NIfTI-1 file (magic 'nX1'; an Analyze 7.5 or damaged header, whose orientation cannot be trusted)");
}

TEST(NiftiReader, BitFlippedGzipIsRefused) {
  Dir d;
  std::vector<float> v(12, 2.f);
  std::string gz = gzip_member(float_nifti(v));
  gz[gz.size() - 6] ^= 0x40;  // inside the CRC32 trailer
  write_bytes(d / "flip.nii.gz", gz);
  auto vol = read_volume(d / "flip.nii.gz");
  ASSERT_FALSE(vol.ok());
  EXPECT_NE(vol.error().find("corrupt compressed data"), std::string::npos) << vol.error();
}

TEST(NiftiReader, BigEndianAndScaledFilesConvert) {
  Dir d;
  // Big-endian int16 with scl_slope 0.5, scl_inter -3: voxels become float.
  std::string h(352, '\0');
  auto be16 = [&](int off, std::int16_t x) { h[std::size_t(off)] = char((x >> 8) & 0xff), h[std::size_t(off) + 1] = char(x & 0xff); };
  auto be32 = [&](int off, std::uint32_t x) {
    for (int i = 0; i < 4; ++i) h[std::size_t(off + i)] = char((x >> (24 - 8 * i)) & 0xff);
  };
  auto bef = [&](int off, float f) { be32(off, std::bit_cast<std::uint32_t>(f)); };
  be32(0, 348);
  be16(40, 3), be16(42, 2), be16(44, 2), be16(46, 1);
  for (int k = 4; k < 8; ++k) be16(40 + 2 * k, 1);
  be16(70, 4), be16(72, 16);
  for (int k = 0; k < 4; ++k) bef(76 + 4 * k, 1.f);
  bef(108, 352.f), bef(112, 0.5f), bef(116, -3.f);
  std::memcpy(&h[344], "n+1", 4);
  for (std::int16_t x : {std::int16_t(-2), std::int16_t(0), std::int16_t(7), std::int16_t(30000)}) {
    h.push_back(char((x >> 8) & 0xff));
    h.push_back(char(x & 0xff));
  }
  write_bytes(d / "be.nii", h);
  auto vol = read_volume(d / "be.nii");
  ASSERT_TRUE(vol.ok()) << vol.error();
  EXPECT_EQ(std::get<std::vector<float>>(vol->voxels), (std::vector<float>{-4.f, -3.f, 0.5f, 14997.f}));
}

TEST(NiftiReader, FourDimensionalAndRgbAreRefused) {
  std::string b = float_nifti(std::vector<float>(12, 1.f));
  const std::int16_t four = 4, three = 3;
  std::memcpy(&b[40], &four, 2);
  std::memcpy(&b[48], &three, 2);
  EXPECT_EQ(parse_nifti_header(b).error(), "4D images (time series) are not supported (dim[4] = 3)");
  std::string c = float_nifti(std::vector<float>(12, 1.f));
  const std::int16_t rgb = 128, bits = 24;
  std::memcpy(&c[70], &rgb, 2);
  std::memcpy(&c[72], &bits, 2);
  EXPECT_EQ(parse_nifti_header(c).error(), "RGB voxels (datatype 128) are not a scalar volume");
}

TEST(MetaImageReader, TruncatedLocalDataAreRefused) {
  Dir d;
  const std::string header = "ObjectType = Image\nNDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\nElementDataFile = LOCAL\n";
  write_bytes(d / "short.mha", header + std::string(100, '\1'));
  EXPECT_EQ(read_volume(d / "short.mha").error(),
            d / "short.mha" + ": file holds 100 bytes of voxels but the header needs 128 (truncated or wrong DimSize)");
  write_bytes(d / "ok.mha", header + std::string(128, '\1'));
  auto v = read_volume(d / "ok.mha");
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_EQ(v->value(3, 3, 3), 257.0);
}

TEST(MetaImageReader, MissingDataFileIsNamed) {
  Dir d;
  write_bytes(d / "a.mhd", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = gone.raw\n");
  EXPECT_EQ(read_volume(d / "a.mhd").error(),
            d / "a.mhd" + ": data file named by ElementDataFile: " + d / "gone.raw" + ": file not found");
}

TEST(MetaImageReader, BadHeaderFieldsSayWhich) {
  Dir d;
  auto err = [&](const std::string& text) {
    write_bytes(d / "h.mha", text + std::string(64, '\0'));
    return read_volume(d / "h.mha").error().substr((d / "h.mha").size() + 2);
  };
  EXPECT_EQ(err("NDims = 3\nDimSize = 2 0 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"),
            "MetaImage DimSize '2 0 2' is not a list of positive sizes");
  EXPECT_EQ(err("NDims = 3\nDimSize = 2 2 2\nElementType = MET_FOO\nElementDataFile = LOCAL\n"),
            "MetaImage ElementType 'MET_FOO' is not a supported scalar type");
  EXPECT_EQ(err("NDims = 3\nDimSize = 2 2 2\nElementSpacing = 1 nan 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"),
            "MetaImage ElementSpacing '1 nan 1' holds an invalid value");
  EXPECT_EQ(err("NDims = 3\nDimSize = 2 2 2\nTransformMatrix = 1 0 0 0 0 0 0 0 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n"),
            "MetaImage TransformMatrix '1 0 0 0 0 0 0 0 1' is singular");
  write_bytes(d / "h.mha", "NDims = 3\nDimSize = 2 2 2\n");
  EXPECT_EQ(read_volume(d / "h.mha").error(), d / "h.mha" + ": not a MetaImage header (no ElementDataFile line in the first 26 bytes)");
}

TEST(MetaImageReader, CompressedTruncatedDataAreRefused) {
  Dir d;
  std::string voxels(4 * 4 * 4 * 2, '\3');
  uLongf n = compressBound(uLong(voxels.size()));
  std::string z(n, '\0');
  compress(reinterpret_cast<Bytef*>(z.data()), &n, reinterpret_cast<const Bytef*>(voxels.data()), uLong(voxels.size()));
  z.resize(n);
  const std::string header = "NDims = 3\nDimSize = 4 4 4\nElementType = MET_SHORT\nCompressedData = True\nElementDataFile = LOCAL\n";
  write_bytes(d / "z.mha", header + z);
  ASSERT_TRUE(read_volume(d / "z.mha").ok()) << read_volume(d / "z.mha").error();
  write_bytes(d / "zcut.mha", header + z.substr(0, z.size() / 2));
  const std::string why = read_volume(d / "zcut.mha").error();
  EXPECT_NE(why.find("bytes of voxels after decompression but the header needs 128"), std::string::npos) << why;
  // A complete zlib stream of no bytes (libFuzzer's MetaImage campaign: the empty first chunk
  // reached memcpy with a null pointer, undefined behaviour that the sanitizer tree reports).
  uLongf e = compressBound(0);
  std::string empty(e, '\0');
  compress(reinterpret_cast<Bytef*>(empty.data()), &e, reinterpret_cast<const Bytef*>(""), 0);
  empty.resize(e);
  const std::string fheader = "NDims = 3\nDimSize = 4 3 2\nElementType = MET_FLOAT\nCompressedData = True\nElementDataFile = LOCAL\n";
  write_bytes(d / "zempty.mha", fheader + empty);
  const std::string none = read_volume(d / "zempty.mha").error();
  EXPECT_NE(none.find("0 bytes of voxels after decompression but the header needs 96"), std::string::npos) << none;
}

TEST(MetaImageWriter, MhdNamesItsFinalDataFileAndLeavesNoTemporaries) {
  Dir d;
  Volume vol;
  vol.geometry.dims = {3, 2, 2};
  vol.geometry.spacing_mm = {0.5, 0.75, 2.0};
  vol.geometry.origin_mm = {-10, 20, 30};
  vol.voxels = std::vector<std::int16_t>{1, -2, 3, -4, 5, -6, 7, -8, 9, -10, 11, -12};
  ASSERT_TRUE(write_volume_file(d / "out.mhd", vol).ok());
  ASSERT_TRUE(write_volume_file(d / "out.mhd", vol).ok());  // a second run replaces, adds nothing
  EXPECT_EQ(d.names(), (std::vector<std::string>{"out.mhd", "out.raw"}));
  std::ifstream in(d / "out.mhd");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("ElementDataFile = out.raw\n"), std::string::npos) << text.str();
  auto back = read_volume(d / "out.mhd");
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->voxels, vol.voxels);
  EXPECT_EQ(back->geometry.origin_mm, vol.geometry.origin_mm);
  EXPECT_EQ(back->geometry.spacing_mm, vol.geometry.spacing_mm);
}

TEST(NiftiReader, AllNanVolumeHasNoFiniteRange) {
  Dir d;
  write_bytes(d / "allnan.nii", float_nifti(std::vector<float>(12, kNan)));
  auto v = read_volume(d / "allnan.nii");
  ASSERT_TRUE(v.ok()) << v.error();
  EXPECT_EQ(v->non_finite_count(), 12u);
  EXPECT_EQ(v->value_range(), (std::pair<double, double>{0.0, 0.0}));
  std::vector<float> some(12, 5.f);
  some[3] = kNan;
  some[4] = -kInf;
  some[7] = -2.f;
  write_bytes(d / "some.nii", float_nifti(some));
  auto s = read_volume(d / "some.nii");
  ASSERT_TRUE(s.ok()) << s.error();
  EXPECT_EQ(s->non_finite_count(), 2u);
  EXPECT_EQ(s->value_range(), (std::pair<double, double>{-2.0, 5.0}));
}

TEST(NiftiReader, MemoryCheckCountsTheNarrowedCopyOfFloatVoxels) {
  // Float voxels that are whole numbers get a uint8/int16/uint16 copy beside the float buffer
  // (store_in_smallest_exact_type), so a float load peaks at 6 bytes a voxel: a claim whose float
  // buffer alone (0.9x the available memory) fits, but whose peak (1.35x) does not, is refused
  // before anything is allocated. The gzip file is a header member and sparse zeros, just large
  // enough for the 1032:1 deflate bound.
  Dir d;
  const std::uint64_t avail = available_memory_bytes();
  ASSERT_GT(avail, 0u);
  const std::uint64_t plane = 2048ull * 2048ull;
  const std::uint64_t z = (avail * 9 / 10 / 4 + plane - 1) / plane;
  if (z > 32767) GTEST_SKIP() << "more memory than a NIfTI-1 claim of 2048x2048x32767 floats needs";
  std::string b = float_nifti({});
  const std::int16_t dims[3] = {2048, 2048, std::int16_t(z)};
  std::memcpy(&b[42], dims, 6);
  const std::string gz = gzip_member(b);
  write_bytes(d / "claim.nii.gz", gz);
  const std::uint64_t voxels = plane * z;
  fs::resize_file(d / "claim.nii.gz", (voxels * 4 + 352) / 1032 + 4096);
  char need[32];
  std::snprintf(need, sizeof need, "%.1f GiB", double(voxels * 6) / double(1ull << 30));
  const auto r = read_volume(d / "claim.nii.gz");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().rfind(d / "claim.nii.gz" + ": needs " + need + " of memory for the voxels (", 0), 0u) << r.error();
}
