// rvx render's classification/segmentation/sampling options and rvx chart, end to end.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rvx_run.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

using rvx::test::run_rvx;
using rvx::test::RvxRun;

class ClassifyCli : public ::testing::Test {
 protected:
  std::string at(const std::string& name) const { return dir / name; }

  // `command` failed with one line that holds `expect`, and `output` was not written.
  void expect_clean_failure(const std::string& command, const std::string& expect, const std::string& output) {
    const RvxRun r = run_rvx(command);
    const std::string printed = r.output();
    EXPECT_NE(r.exit_code, 0) << command;
    EXPECT_NE(printed.find(expect), std::string::npos) << command << " -> " << printed;
    EXPECT_EQ(std::count(printed.begin(), printed.end(), '\n'), 1) << printed;
    EXPECT_FALSE(fs::exists(output)) << command;
  }

  rvx::test::ScratchDir dir{"rvx_classify_cli"};
};

TEST_F(ClassifyCli, RenderWithPresetWindowShadingAndSamplingOptions) {
  const RvxRun r = run_rvx("render --tf ct-bone --window 1000 --level 600 --shading --no-ess --ert 0.9 --step 1 "
                    "--size 32x32 --stats " + at("s.json") + " -o " + at("a.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output();
  EXPECT_TRUE(fs::exists(at("a.png")));
  const std::string json = rvx::test::read_file(at("s.json"));
  EXPECT_NE(json.find("\"samples_skipped\": 0,"), std::string::npos) << json;
  EXPECT_NE(json.find("\"rays_terminated_early\": "), std::string::npos);
  EXPECT_NE(json.find("\"step_mm\": 1.000000"), std::string::npos);
}

TEST_F(ClassifyCli, RenderAalAtlasOnColin27) {
  const std::string t = "/usr/share/mricron/templates/";
  const RvxRun r = run_rvx("render --volume " + t + "ch2bet.nii.gz --labels " + t + "aal.nii.gz --label-table " + t +
                    "aal.nii.txt --size 24x24 --stats " + at("s.json") + " -o " + at("aal.png"));
  ASSERT_EQ(r.exit_code, 0) << r.output();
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
  for (const auto& c : cases)
    expect_clean_failure("render " + c.args + " --size 8x8 -o " + at("x.png"), c.expect, at("x.png"));
}

TEST_F(ClassifyCli, ChartWritesSvgAndCsv) {
  const RvxRun r = run_rvx("chart speed-accuracy --scenes demo --size 16x16 --repeat 1 -o " + at("c.svg"));
  ASSERT_EQ(r.exit_code, 0) << r.output();
  std::ifstream svg(at("c.svg")), csv(at("c.csv"));
  ASSERT_TRUE(svg && csv);
  std::stringstream s, c;
  s << svg.rdbuf();
  c << csv.rdbuf();
  EXPECT_NE(s.str().find("</svg>"), std::string::npos);
  EXPECT_NE(s.str().find("frame time (ms"), std::string::npos);
  EXPECT_NE(s.str().find("Pareto"), std::string::npos);
  const std::string table = c.str();
  // header + 60 configurations at the default classification (auto) + 5 steps x (point, point
  // jitter, pre-integrated, both, adaptive) + 10 refined (blocks of 2 and 4)
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 96);
  EXPECT_NE(table.find("1/2v oc ess .99 auto jit r4t3,"), std::string::npos);
  EXPECT_NE(table.find(",classify,jitter,peer,ring_pct\n"), std::string::npos);
  EXPECT_NE(table.find("1/2v oc ess .99 pre jit,"), std::string::npos);
  EXPECT_NE(table.find("1/2v oc ess .99 adapt jit,"), std::string::npos);
  EXPECT_NE(r.output().find("bitwise identical"), std::string::npos) << r.output();
  EXPECT_NE(r.output().find("rings (coherent error, <= 0: none): fixed phase"), std::string::npos) << r.output();
  // The demo has a mesh, which the VTK peer cannot render: the chart says so instead of points.
  EXPECT_NE(s.str().find("VTK not run"), std::string::npos);
}

TEST_F(ClassifyCli, ChartBadArguments) {
  RvxRun r = run_rvx("chart speed-accuracy -o " + at("c.png"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output().find("must end in .svg"), std::string::npos);
  r = run_rvx("chart speed-accuracy --scenes nope -o " + at("c.svg"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output().find("unknown scene 'nope'"), std::string::npos);
  EXPECT_FALSE(fs::exists(at("c.svg")));
  EXPECT_FALSE(fs::exists(at("c.csv")));
  r = run_rvx("chart pie -o " + at("c.svg"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output().find("unknown chart 'pie'"), std::string::npos);
}

// The view options take the values `rvx render` takes, with its limits and messages; the
// repetition count is a whole decimal number.
TEST_F(ClassifyCli, ChartStrictNumbers) {
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"--threads 4x", "--threads: expected a positive thread count, got '4x'"},
      {"--threads 0x4", "--threads: expected a positive thread count"},
      {"--repeat 2.5", "--repeat: expected a positive count, got '2.5'"},
      {"--repeat 3x", "--repeat: expected a positive count"},
      {"--size 16x16x", "--size: expected WxH with 1..16384 pixels per side, got '16x16x'"},
      {"--azimuth 1e", "--azimuth: expected degrees"},
      {"--elevation 120", "--elevation: expected degrees between -90 and 90, got '120'"},
  };
  for (const auto& c : cases)
    expect_clean_failure("chart speed-accuracy --scenes demo " + c.args + " -o " + at("c.svg"), c.expect, at("c.svg"));
}

}  // namespace
