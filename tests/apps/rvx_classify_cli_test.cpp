// rvx render's classification/segmentation/sampling options and rvx chart, end to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code;
  std::string out;
};

CliRun rvx(const std::string& args) {
  const fs::path log = fs::temp_directory_path() / ("rvx_classify_cli_" + std::to_string(::getpid()) + ".log");
  const std::string cmd = std::string(RVX_RVX_EXE) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  fs::remove(log);
  return {WEXITSTATUS(status), text.str()};
}

class ClassifyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() /
          ("rvx_classify_cli_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string at(const std::string& name) const { return (dir / name).string(); }
  fs::path dir;
};

TEST_F(ClassifyCli, RenderWithPresetWindowShadingAndSamplingOptions) {
  const CliRun r = rvx("render --tf ct-bone --window 1000 --level 600 --shading --no-ess --ert 0.9 --step 1 "
                    "--size 32x32 --stats " + at("s.json") + " -o " + at("a.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(at("a.png")));
  std::ifstream in(at("s.json"));
  std::stringstream json;
  json << in.rdbuf();
  EXPECT_NE(json.str().find("\"samples_skipped\": 0,"), std::string::npos) << json.str();
  EXPECT_NE(json.str().find("\"rays_terminated_early\": "), std::string::npos);
  EXPECT_NE(json.str().find("\"step_mm\": 1.000000"), std::string::npos);
}

TEST_F(ClassifyCli, RenderAalAtlasOnColin27) {
  const std::string t = "/usr/share/mricron/templates/";
  const CliRun r = rvx("render --volume " + t + "ch2bet.nii.gz --labels " + t + "aal.nii.gz --label-table " + t +
                    "aal.nii.txt --size 24x24 --stats " + at("s.json") + " -o " + at("aal.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(at("aal.png")));
}

TEST_F(ClassifyCli, BadOptionsFailWithOneLineAndNoOutput) {
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"--window -5", "--window: expected a window width"},
      {"--level x", "--level: expected a level"},
      {"--tf nosuch", "--tf: 'nosuch' is neither a preset (ct-bone"},
      {"--tf /nonexistent/t.json", "/nonexistent/t.json: cannot open"},
      {"--labels /nonexistent/seg.nii.gz", "/nonexistent/seg.nii.gz: file not found"},  // on the demo
      {"--volume /usr/share/mricron/templates/ch2bet.nii.gz --labels /usr/share/mricron/templates/aal.nii.gz "
       "--label-table /nonexistent/t.json",
       "/nonexistent/t.json: file not found"},
      {"--label-table /nonexistent/t.json", "--label-table: needs a label volume (--labels)"},  // on the demo
      {"--series 1.2.3", "--series: '1.2.3' needs a DICOM folder in --volume"},
      {"--step 0x10", "--step: expected a step in mm"},
  };
  for (const auto& c : cases) {
    const CliRun r = rvx("render " + c.args + " --size 8x8 -o " + at("x.png"));
    EXPECT_NE(r.code, 0) << c.args;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << " -> " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(fs::exists(at("x.png"))) << c.args;
  }
}

TEST_F(ClassifyCli, ChartWritesSvgAndCsv) {
  const CliRun r = rvx("chart speed-accuracy --scenes demo --size 16x16 --repeat 1 -o " + at("c.svg"));
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream svg(at("c.svg")), csv(at("c.csv"));
  ASSERT_TRUE(svg && csv);
  std::stringstream s, c;
  s << svg.rdbuf();
  c << csv.rdbuf();
  EXPECT_NE(s.str().find("</svg>"), std::string::npos);
  EXPECT_NE(s.str().find("frame time (ms"), std::string::npos);
  EXPECT_NE(s.str().find("Pareto"), std::string::npos);
  const std::string table = c.str();
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 61);  // header + 60 configurations
  EXPECT_NE(r.out.find("bitwise identical"), std::string::npos) << r.out;
}

TEST_F(ClassifyCli, ChartBadArguments) {
  CliRun r = rvx("chart speed-accuracy -o " + at("c.png"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("must end in .svg"), std::string::npos);
  r = rvx("chart speed-accuracy --scenes nope -o " + at("c.svg"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("unknown scene 'nope'"), std::string::npos);
  EXPECT_FALSE(fs::exists(at("c.svg")));
  EXPECT_FALSE(fs::exists(at("c.csv")));
  r = rvx("chart pie -o " + at("c.svg"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("unknown chart 'pie'"), std::string::npos);
}

}  // namespace
