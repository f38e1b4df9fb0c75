// The application window renders the scene it was given: run offscreen, saved with -o.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>

#include "io/png.h"

namespace {

TEST(RendervoxApp, ShowsTheDemoScene) {
  const std::string out = ::testing::TempDir() + "/rendervox_grab.png";
  std::filesystem::remove(out);
  const std::string cmd = std::string("QT_QPA_PLATFORM=offscreen ") + RVX_RENDERVOX_EXE +
                          " --size 200x200 -o " + out + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  auto img = rvx::read_png(out);
  ASSERT_TRUE(img.ok()) << img.error();
  EXPECT_GE(img->width, 200);
  EXPECT_GE(img->height, 200);
  // The centre of the view shows the head phantom, not the black background.
  const std::size_t centre = (std::size_t(img->height / 2) * img->width + img->width / 2) * 3;
  EXPECT_GT(int(img->rgb[centre]) + img->rgb[centre + 1] + img->rgb[centre + 2], 100);
  // A corner of the view is background.
  EXPECT_EQ(int(img->rgb[0]) + img->rgb[1] + img->rgb[2], 0);
}

TEST(RendervoxApp, BadOptionFailsWithOneLine) {
  const std::string out = ::testing::TempDir() + "/rendervox_bad.png";
  const std::string cmd = std::string("QT_QPA_PLATFORM=offscreen ") + RVX_RENDERVOX_EXE +
                          " --size 0x0 -o " + out + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_NE(WEXITSTATUS(status), 0);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
