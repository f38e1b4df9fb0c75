// `rvx render --save-scene` and `--scene`: a scene file renders bit for bit the image the options
// rendered; `-o OUT.dcm` writes a Secondary Capture.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/png.h"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string err;
};

class RvxScene : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::path(::testing::TempDir()) / ("rvx_scene_cli_" + std::to_string(::getpid()))).string();
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  Outcome rvx(const std::string& args) {
    const std::string err = dir_ + "/stderr.txt";
    const int status = std::system((std::string(RVX_RVX_EXE) + " " + args + " >/dev/null 2>" + err).c_str());
    std::ifstream in(err);
    std::stringstream s;
    s << in.rdbuf();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
  }
  std::string dir_;
};

TEST_F(RvxScene, SceneFileRendersTheSameImage) {
  const std::string direct = dir_ + "/direct.png", scene = dir_ + "/s.rvxscene", again = dir_ + "/again.png";
  Outcome r = rvx("render --size 96x80 --azimuth 30 --elevation 15 --zoom 1.3 --pan 4,-2 --tf ct-bone --shading -o " +
              direct + " --save-scene " + scene);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(scene));
  r = rvx("render --scene " + scene + " -o " + again);
  ASSERT_EQ(r.code, 0) << r.err;
  auto a = rvx::read_png(direct), b = rvx::read_png(again);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->width, 96);
  EXPECT_EQ(a->height, 80);
  EXPECT_TRUE(a->rgb == b->rgb) << "the scene file renders a different image";
  // Options over the scene change its view.
  r = rvx("render --scene " + scene + " --size 48x40 -o " + again);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(rvx::read_png(again)->width, 48);
}

TEST_F(RvxScene, SceneErrorsNameTheFileAndKey) {
  const std::string scene = dir_ + "/bad.rvxscene";
  std::ofstream(scene) << R"({"format": "rendervox-scene", "version": 1, "camera": {"zoom": 2, "tilt": 3}})";
  Outcome r = rvx("render --scene " + scene + " -o " + dir_ + "/x.png");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("bad.rvxscene: camera.tilt: unknown key"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ + "/x.png"));
  std::ofstream(scene) << R"({"format": "rendervox-scene", "version": 1})";
  r = rvx("render --scene " + scene + " --tf ct-bone -o " + dir_ + "/x.png");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("--tf: cannot be combined with --scene"), std::string::npos) << r.err;
  r = rvx("render --size 32x32");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("-o: an output file is required"), std::string::npos) << r.err;
}

TEST_F(RvxScene, DicomOutputIsASecondaryCapture) {
  const std::string out = dir_ + "/demo.dcm";
  Outcome r = rvx("render --size 40x30 -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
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
