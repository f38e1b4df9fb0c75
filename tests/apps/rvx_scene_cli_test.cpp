// `rvx render --save-scene` and `--scene`: a scene file renders bit for bit the image the options
// rendered; `-o OUT.dcm` writes a Secondary Capture.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rvx_run.h"
#include "io/png.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using rvx::test::run_rvx;

class RvxScene : public ::testing::Test {
 protected:
  rvx::test::ScratchDir scratch_{"rvx_scene_cli"};
  const std::string dir_ = scratch_.str();
};

TEST_F(RvxScene, SceneFileRendersTheSameImage) {
  const std::string direct = dir_ + "/direct.png", scene = dir_ + "/s.rvxscene", again = dir_ + "/again.png";
  auto r = run_rvx("render --size 96x80 --azimuth 30 --elevation 15 --zoom 1.3 --pan 4,-2 --tf ct-bone --shading -o " +
              direct + " --save-scene " + scene);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(scene));
  r = run_rvx("render --scene " + scene + " -o " + again);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto a = rvx::read_png(direct), b = rvx::read_png(again);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->width, 96);
  EXPECT_EQ(a->height, 80);
  EXPECT_TRUE(a->rgb == b->rgb) << "the scene file renders a different image";
  // Options over the scene change its view.
  r = run_rvx("render --scene " + scene + " --size 48x40 -o " + again);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(rvx::read_png(again)->width, 48);
}

TEST_F(RvxScene, SceneErrorsNameTheFileAndKey) {
  const std::string scene = dir_ + "/bad.rvxscene";
  std::ofstream(scene) << R"({"format": "rendervox-scene", "version": 1, "camera": {"zoom": 2, "tilt": 3}})";
  auto r = run_rvx("render --scene " + scene + " -o " + dir_ + "/x.png");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("bad.rvxscene: camera.tilt: unknown key"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/x.png"));
  std::ofstream(scene) << R"({"format": "rendervox-scene", "version": 1})";
  r = run_rvx("render --scene " + scene + " --tf ct-bone -o " + dir_ + "/x.png");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--tf: cannot be combined with --scene"), std::string::npos) << r.err;
  r = run_rvx("render --size 32x32");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("-o: an output file is required"), std::string::npos) << r.err;
}

TEST_F(RvxScene, DicomOutputIsASecondaryCapture) {
  const std::string out = dir_ + "/demo.dcm";
  auto r = run_rvx("render --size 40x30 -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out, std::ios::binary);
  std::string head(132, '\0');
  in.read(head.data(), 132);
  EXPECT_EQ(head.substr(128, 4), "DICM");
  if (std::system("command -v dciodvfy >/dev/null 2>&1") != 0) GTEST_SKIP() << "dciodvfy not installed";
  const std::string report = dir_ + "/dciodvfy.txt";
  std::system(("dciodvfy -new " + out + " >" + report + " 2>&1").c_str());
  std::ifstream rep(report);
  std::string line, errors;
  while (std::getline(rep, line))
    if (line.rfind("Error", 0) == 0) errors += line + "\n";
  EXPECT_TRUE(errors.empty()) << errors;
}

}  // namespace
