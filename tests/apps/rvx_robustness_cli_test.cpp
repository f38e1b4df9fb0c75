// Command-line cases from the robustness review: outputs that must not appear half-way (a
// failing --stats leaves no PNG), an output path that is a folder, a FIFO as input, hexadecimal
// and overflowing numbers, the field of view's bounds, Latin-1 text in JSON, .mhd output.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dicom_test_writer.h"

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class RvxRobustness : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rvx_rcli_" + std::to_string(getpid()) + "_" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string p(const std::string& n) const { return (dir_ / n).string(); }
  CliRun rvx(const std::string& args) const {
    const std::string cmd = "timeout -s KILL 60 " + std::string(RVX_RVX_EXE) + " " + args + " >" + p("o.txt") + " 2>" + p("e.txt");
    const int st = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = slurp(p("o.txt"));
    r.err = slurp(p("e.txt"));
    fs::remove(p("o.txt"));
    fs::remove(p("e.txt"));
    return r;
  }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& e : fs::directory_iterator(dir_)) n.push_back(e.path().filename().string());
    std::sort(n.begin(), n.end());
    return n;
  }
  static int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }
  fs::path dir_;
};

}  // namespace

TEST_F(RvxRobustness, FailingStatsLeavesNoPng) {
  const CliRun r = rvx("render --size 16x16 --stats /proc/self/s.json -o " + p("x.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("/proc/self/s.json"), std::string::npos) << r.err;
  EXPECT_TRUE(names().empty()) << names().front();
  const CliRun ok = rvx("render --size 16x16 --stats " + p("s.json") + " -o " + p("x.png"));
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(names(), (std::vector<std::string>{"s.json", "x.png"}));
}

TEST_F(RvxRobustness, OutputThatIsAFolderIsNamed) {
  fs::create_directories(p("existing_dir.png"));
  const CliRun r = rvx("render --size 16x16 -o " + p("existing_dir.png"));
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "rvx: -o: '" + p("existing_dir.png") + "' is a folder\n");
}

TEST_F(RvxRobustness, FifoInputIsRefusedWithoutBlocking) {
  for (const std::string name : {"pipe.nii", "pipe.dcm", "pipe.off"}) {
    ASSERT_EQ(mkfifo(p(name).c_str(), 0600), 0);
    const CliRun r = name.ends_with(".off") ? rvx("render --mesh " + p(name) + " -o " + p("x.png")) : rvx("info " + p(name));
    EXPECT_EQ(r.code, 1) << name;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(p(name) + ": not a regular file"), std::string::npos) << r.err;
    fs::remove(p(name));
  }
}

TEST_F(RvxRobustness, NumbersAreDecimalAndFinite) {
  const CliRun hex = rvx("render --step 0x10 -o " + p("x.png"));
  EXPECT_EQ(hex.code, 1);
  EXPECT_NE(hex.err.find("--step"), std::string::npos) << hex.err;
  std::ofstream(p("t.json")) << R"({"points": [{"value": 0, "rgba": [0,0,0,0]}, {"value": 1e400, "rgba": [1,1,1,1]}]})";
  const CliRun big = rvx("render --tf " + p("t.json") + " -o " + p("x.png"));
  EXPECT_EQ(big.code, 1);
  EXPECT_EQ(lines(big.err), 1) << big.err;
  EXPECT_EQ(big.err.find("internal error"), std::string::npos) << big.err;
  EXPECT_NE(big.err.find(p("t.json") + ": not valid JSON"), std::string::npos) << big.err;
  const CliRun wl = rvx("render --tf ct-bone --window 1e308 --level 1e308 -o " + p("x.png"));
  EXPECT_EQ(wl.code, 1);
  EXPECT_NE(wl.err.find("--window"), std::string::npos) << wl.err;
  EXPECT_FALSE(fs::exists(p("x.png")));
}

TEST_F(RvxRobustness, FieldOfViewBoundsAgree) {
  const CliRun r = rvx("render --projection perspective --fov 179 --size 16x16 -o " + p("x.png"));
  EXPECT_EQ(r.code, 0) << r.err;
  const CliRun over = rvx("render --projection perspective --fov 179.5 --size 16x16 -o " + p("y.png"));
  EXPECT_EQ(over.code, 1);
  EXPECT_NE(over.err.find("--fov"), std::string::npos) << over.err;
}

TEST_F(RvxRobustness, Latin1DescriptionInSeriesJson) {
  rvx::test::SliceSpec s;
  s.description = "Sch\xe4" "del";
  s.pixels.assign(std::size_t(s.rows * s.columns), 7);
  rvx::test::write_dicom(p("a.dcm"), s);
  const CliRun r = rvx("series " + dir_.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["series"][0]["description"], "Sch\xc3\xa4" "del");
}

TEST_F(RvxRobustness, ConvertToMhdWritesTheNamedPairOnly) {
  rvx::test::SliceSpec s;
  s.pixels.assign(std::size_t(s.rows * s.columns), 11);
  rvx::test::write_dicom(p("a.dcm"), s);
  for (int run = 0; run < 2; ++run) {
    const CliRun r = rvx("convert " + p("a.dcm") + " " + p("out.mhd"));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  EXPECT_EQ(names(), (std::vector<std::string>{"a.dcm", "out.mhd", "out.raw"}));
  EXPECT_NE(slurp(p("out.mhd")).find("ElementDataFile = out.raw\n"), std::string::npos);
  const CliRun info = rvx("info " + p("out.mhd"));
  EXPECT_EQ(info.code, 0) << info.err;
}

TEST_F(RvxRobustness, InfoOfAnAllNanVolumeSaysSo) {
  // 2x2x1 float32 NIfTI-1, every voxel NaN.
  std::string h(352, '\0');
  auto put = [&](int off, const void* v, int n) { std::memcpy(&h[std::size_t(off)], v, std::size_t(n)); };
  const std::int32_t size = 348;
  const std::int16_t dim[8] = {3, 2, 2, 1, 1, 1, 1, 1}, type[2] = {16, 32};
  const float pixdim[4] = {1, 1, 1, 1}, offset = 352.f;
  put(0, &size, 4), put(40, dim, 16), put(70, type, 4), put(76, pixdim, 16), put(108, &offset, 4);
  std::memcpy(&h[344], "n+1", 4);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 4; ++i) h.append(reinterpret_cast<const char*>(&nan), 4);
  std::ofstream(p("nan.nii"), std::ios::binary) << h;
  const CliRun r = rvx("info " + p("nan.nii") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["min"].is_null());
  EXPECT_TRUE(j["max"].is_null());
  EXPECT_EQ(j["non_finite_voxels"], 4);
  const CliRun render = rvx("render --volume " + p("nan.nii") + " --size 16x16 -o " + p("nan.png"));
  EXPECT_EQ(render.code, 0) << render.err;
}
