// The rendervox executable as scripts run it: --screenshot gives bit for bit what rvx render gives
// for the scene, --save-scene writes the scene, --window-shot saves the window (and, under Xvfb,
// matches the baseline picture of the main window).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/png.h"
#include "render/image.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

int run(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class Rendervox : public ::testing::Test {
 protected:
  rvx::test::ScratchDir scratch_{"rendervox"};
  const std::string dir_ = scratch_.str();
  // Offscreen, with its own settings folder (recent files) under the test's folder.
  std::string app(const std::string& args) const {
    return "QT_QPA_PLATFORM=offscreen XDG_CONFIG_HOME=" + dir_ + " " + RVX_RENDERVOX_EXE + " " + args + " >" + dir_ +
           "/out.txt 2>&1";
  }
  std::string output() const {
    std::ifstream in(dir_ + "/out.txt");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

TEST_F(Rendervox, ScreenshotIsWhatRvxRenders) {
  const std::string scene = dir_ + "/s.rvxscene", a = dir_ + "/rvx.png", b = dir_ + "/app.png";
  ASSERT_EQ(run(std::string(RVX_RVX_EXE) + " render --size 120x90 --azimuth 25 --elevation 10 --tf ct-soft-tissue "
                                         "--shading --save-scene " + scene + " -o " + a + " >/dev/null"),
            0);
  ASSERT_EQ(run(app("--scene " + scene + " --screenshot " + b)), 0) << output();
  auto x = rvx::read_png(a), y = rvx::read_png(b);
  ASSERT_TRUE(x.ok() && y.ok());
  EXPECT_EQ(y->width, 120);
  EXPECT_EQ(y->height, 90);
  EXPECT_TRUE(x->rgb == y->rgb) << "rendervox --screenshot differs from rvx render --scene";
  // The options themselves, without a scene file: the same frame as rvx render with them.
  ASSERT_EQ(run(app("--size 120x90 --azimuth 25 --elevation 10 --tf ct-soft-tissue --shading --screenshot " + b)), 0)
      << output();
  EXPECT_TRUE(rvx::read_png(b)->rgb == x->rgb);
}

TEST_F(Rendervox, SaveSceneWritesTheSceneAndExits) {
  const std::string scene = dir_ + "/x.rvxscene";
  ASSERT_EQ(run(app("--size 64x48 --tf ct-bone --zoom 2 --save-scene " + scene)), 0) << output();
  std::ifstream in(scene);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find("\"source\": \"ct-bone\""), std::string::npos);
  EXPECT_NE(s.str().find("\"zoom\": 2.0"), std::string::npos);
  EXPECT_NE(s.str().find("\"width\": 64"), std::string::npos);
}

TEST_F(Rendervox, BadInputFailsWithOneLineAndNoFile) {
  const std::string out = dir_ + "/bad.png";
  EXPECT_NE(run(app("--size 0x0 --screenshot " + out)), 0);
  EXPECT_NE(output().find("--size"), std::string::npos) << output();
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(run(app("/no/such/volume.nii.gz --screenshot " + out)), 0);
  EXPECT_NE(output().find("/no/such/volume.nii.gz"), std::string::npos) << output();
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Rendervox, WindowShotSavesTheWindow) {
  const std::string out = dir_ + "/window.png";
  ASSERT_EQ(run(app("--window-shot " + out)), 0) << output();
  auto img = rvx::read_png(out);
  ASSERT_TRUE(img.ok()) << img.error();
  EXPECT_GE(img->width, 800);
  EXPECT_GE(img->height, 500);
}

// The main window under a real X server (Xvfb), against testdata/gui/main_window.png: the layout,
// the panels and the rendered demo. RVX_UPDATE_GOLDEN=1 writes the baseline.
TEST_F(Rendervox, MainWindowUnderXvfbMatchesTheBaseline) {
  if (run("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "xvfb-run (Debian xvfb) not installed";
  const std::string out = dir_ + "/xvfb.png";
  const std::string cmd = "XDG_CONFIG_HOME=" + dir_ + " xvfb-run -a -s '-screen 0 1600x1000x24' " + RVX_RENDERVOX_EXE +
                          " --window-shot " + out + " >" + dir_ + "/out.txt 2>&1";
  ASSERT_EQ(run(cmd), 0) << output();
  auto shot = rvx::read_png(out);
  ASSERT_TRUE(shot.ok()) << shot.error();
  const std::string baseline = std::string(RVX_TESTDATA_DIR) + "/gui/main_window.png";
  if (const char* u = std::getenv("RVX_UPDATE_GOLDEN"); u && std::string(u) == "1") {
    fs::create_directories(fs::path(baseline).parent_path());
    fs::copy_file(out, baseline, fs::copy_options::overwrite_existing);
    GTEST_SKIP() << "wrote " << baseline;
  }
  auto base = rvx::read_png(baseline);
  ASSERT_TRUE(base.ok()) << base.error();
  ASSERT_EQ(shot->width, base->width);
  ASSERT_EQ(shot->height, base->height);
  // Fonts and widget styles are the distribution's: a few pixels may differ, the picture not.
  const auto diff = rvx::compare_rgb8(shot->rgb, base->rgb, 16);
  EXPECT_LT(double(diff.pixels_over), 0.01 * shot->width * shot->height) << "rmse " << diff.rmse;
  EXPECT_LT(diff.rmse, 6.0);
}

}  // namespace
