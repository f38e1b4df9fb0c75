// `rvx render` on bad input: one clear line naming the file or option, non-zero exit, no output
// file, no crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include "rvx_run.h"
#include "test_support.h"

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
using rvx::test::run_rvx;
using rvx::test::RvxRun;

class RvxBadInput : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& content) { return dir_.write(name, content); }

  // The run failed cleanly with a single line that mentions `needle`, and wrote nothing.
  void expect_clean_failure(const std::string& args, const std::string& needle) {
    const RvxRun r = run_rvx(args + " -o " + output_);
    EXPECT_FALSE(r.crashed) << args;
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "stderr: " << r.err;
    EXPECT_FALSE(fs::exists(output_)) << args;
  }

  rvx::test::ScratchDir dir_{"rvx_cli"};
  std::string output_ = dir_ / "out.png";
};

TEST_F(RvxBadInput, MissingVolumeFile) {
  expect_clean_failure("render --volume /no/such/head.nii.gz", "/no/such/head.nii.gz");
}

TEST_F(RvxBadInput, UnreadableVolumeFile) {
  const std::string path = write("garbage.nii", std::string(400, 'x'));
  expect_clean_failure("render --volume " + path, path);
}

TEST_F(RvxBadInput, UnsupportedExtensions) {
  const std::string txt = write("head.txt", "hello");
  expect_clean_failure("render --volume " + txt, "unsupported");
  const std::string xyz = write("tool.xyz", "1 2 3");
  expect_clean_failure("render --mesh " + xyz, "tool.xyz");
}

TEST_F(RvxBadInput, MeshWithNaN) {
  const std::string off = write("nan.off", "OFF\n3 1 0\n0 0 0\nnan 1 0\n0 0 1\n3 0 1 2\n");
  expect_clean_failure("render --mesh " + off, "nan.off");
}

TEST_F(RvxBadInput, MeshWithOutOfRangeIndices) {
  const std::string off = write("bad_index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 0 1\n3 0 1 7\n");
  expect_clean_failure("render --mesh " + off, "bad_index.off");
  const std::string obj = write("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  expect_clean_failure("render --mesh " + obj, "bad_index.obj");
}

TEST_F(RvxBadInput, ZeroSizeVolume) {
  // A NIfTI-1 header (348 bytes + 4 extension bytes) claiming 0 x 4 x 4 uint8 voxels.
  std::string hdr(352, '\0');
  auto put32 = [&](int off, std::int32_t v) { std::memcpy(&hdr[off], &v, 4); };
  auto put16 = [&](int off, std::int16_t v) { std::memcpy(&hdr[off], &v, 2); };
  auto putf = [&](int off, float v) { std::memcpy(&hdr[off], &v, 4); };
  put32(0, 348);
  const std::int16_t dims[8] = {3, 0, 4, 4, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) put16(40 + 2 * i, dims[i]);
  put16(70, 2);  // DT_UNSIGNED_CHAR
  put16(72, 8);
  for (int i = 0; i < 8; ++i) putf(76 + 4 * i, 1.f);
  putf(108, 352.f);
  std::memcpy(&hdr[344], "n+1\0", 4);
  const std::string path = write("empty.nii", hdr);
  expect_clean_failure("render --volume " + path, path);
}

TEST_F(RvxBadInput, BadSize) {
  for (const char* size : {"0x5", "abc", "100", "-4x4", "99999x2"})
    expect_clean_failure(std::string("render --size ") + size, "--size");
}

// Values are whole decimal strings: trailing junk, hexadecimal, signs, spaces and non-finite
// numbers are refused, naming the option.
TEST_F(RvxBadInput, StrictNumbers) {
  for (const char* v : {"4x", "0x4", "+4", "2.5", " 4", ""})
    expect_clean_failure(std::string("render --threads '") + v + "'", "--threads: expected a positive thread count");
  for (const char* v : {"12abc", "0x10", "1e3"})
    expect_clean_failure(std::string("render --cells '") + v + "'", "--cells: expected a positive cell count");
  for (const char* v : {"0x10", "1mm", "inf", "nan", ".5.5", "+1"})
    expect_clean_failure(std::string("render --step '") + v + "'", "--step: expected a step in mm");
  for (const char* v : {"16x16x", "16x 16", "16X16", "+16x16", "0x10", "16x0x10"})
    expect_clean_failure(std::string("render --size '") + v + "'", "--size: expected WxH");
  for (const char* v : {"#12345", "#1234567", "#12345g", "123456"})
    expect_clean_failure(std::string("render --background '") + v + "'", "--background: expected #RRGGBB");
}

TEST_F(RvxBadInput, BadOptionsAndOutput) {
  expect_clean_failure("render --method fastest", "--method");
  expect_clean_failure("render --bogus", "--bogus");
  expect_clean_failure("render --zoom", "--zoom");
  const RvxRun r = run_rvx("render -o " + (dir_.path() / "missing_dir" / "x.png").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  const RvxRun jpg = run_rvx("render -o " + dir_ / "x.jpg");
  EXPECT_NE(jpg.exit_code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "x.jpg"));
}

TEST(RvxRender, DemoWritesPngAndStats) {
  const fs::path dir = fs::path(::testing::TempDir());
  const std::string png = (dir / "demo_cli.png").string(), json = (dir / "demo_cli.json").string();
  fs::remove(png);
  fs::remove(json);
  const RvxRun r = run_rvx("render --size 64x48 --stats " + json + " -o " + png);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("demo_cli.png"), std::string::npos);
  ASSERT_TRUE(fs::exists(png));
  const std::string stats = rvx::test::read_file(json);
  for (const char* key : {"\"rays\"", "\"samples\"", "\"ray_face_tests\"", "\"intercepted_faces\"", "\"render_ms\""})
    EXPECT_NE(stats.find(key), std::string::npos) << key;
  EXPECT_NE(stats.find("\"width\": 64"), std::string::npos);
  EXPECT_NE(stats.find("\"height\": 48"), std::string::npos);
}

// --repeat renders one view N times in one process: the stats carry the first frame's keys and
// the run's (first frame, warm median and minimum of the others, each frame's time, the one-time
// work done in the first), and the image is the first frame's, whatever --turn does after it.
TEST(RvxRender, RepeatReportsFirstAndWarmFrames) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("rvx_repeat_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string one = (dir / "one.png").string(), many = (dir / "many.png").string(),
                    json_path = (dir / "many.json").string();
  ASSERT_EQ(run_rvx("render --size 48x40 -o " + one).exit_code, 0);
  const RvxRun r = run_rvx("render --size 48x40 --repeat 4 --turn 15 --stats " + json_path + " -o " + many);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 warm frames"), std::string::npos) << r.out;
  EXPECT_EQ(rvx::test::read_file(one), rvx::test::read_file(many));  // the first frame is the view the options describe
  const nlohmann::json j = nlohmann::json::parse(rvx::test::read_file(json_path));
  EXPECT_EQ(j["width"], 48);
  EXPECT_EQ(j["frames"], 4);
  EXPECT_EQ(j["turn_deg"], 15.0);
  ASSERT_EQ(j["frame_ms"].size(), 4u);
  std::vector<double> frames = j["frame_ms"].get<std::vector<double>>();
  EXPECT_EQ(j["first_frame_ms"].get<double>(), frames[0]);
  std::vector<double> warm(frames.begin() + 1, frames.end());
  std::sort(warm.begin(), warm.end());
  EXPECT_EQ(j["warm_min_ms"].get<double>(), warm[0]);
  EXPECT_EQ(j["warm_median_ms"].get<double>(), warm[1]);
  ASSERT_EQ(j["frame_cpu_ms"].size(), 4u);
  std::vector<double> cpu = j["frame_cpu_ms"].get<std::vector<double>>();
  std::sort(cpu.begin() + 1, cpu.end());
  EXPECT_EQ(j["warm_median_cpu_ms"].get<double>(), cpu[2]);
  // The demo's bricks and tables are built in the first frame; the faces are prepared before it.
  EXPECT_GT(j["bricks_ms"].get<double>(), 0.0);
  EXPECT_GT(j["occupancy_ms"].get<double>(), 0.0);
  EXPECT_GT(j["lut_ms"].get<double>(), 0.0);
  EXPECT_GT(j["faces_prepare_ms"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["one_time_ms"].get<double>(), j["faces_prepare_ms"].get<double>() + j["bricks_ms"].get<double>() +
                                                        j["occupancy_ms"].get<double>() + j["lut_ms"].get<double>());
  EXPECT_GE(frames[0], j["render_ms"].get<double>());  // the first frame's render plus its faces
  // One frame: the warm keys are there, empty.
  ASSERT_EQ(run_rvx("render --size 16x16 --stats " + json_path + " -o " + many).exit_code, 0);
  const nlohmann::json single = nlohmann::json::parse(rvx::test::read_file(json_path));
  EXPECT_EQ(single["frames"], 1);
  EXPECT_TRUE(single["warm_median_ms"].is_null());
  EXPECT_TRUE(single["warm_median_cpu_ms"].is_null());
  fs::remove_all(dir);
}

TEST_F(RvxBadInput, BadRepeatAndTurn) {
  expect_clean_failure("render --repeat 0", "--repeat");
  expect_clean_failure("render --repeat two", "--repeat");
  expect_clean_failure("render --turn 400", "--turn");
}

}  // namespace
