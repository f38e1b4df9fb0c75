#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/png.h"

namespace rvx {
namespace {

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(Png, RoundTripsPixelsExactly) {
  Rgb8Image img{3, 2, {}};
  for (int i = 0; i < 18; ++i) img.rgb.push_back(std::uint8_t(i * 14));
  const std::string path = temp_path("roundtrip.png");
  ASSERT_TRUE(write_png(path, img).ok());
  auto back = read_png(path);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->width, 3);
  EXPECT_EQ(back->height, 2);
  EXPECT_EQ(back->rgb, img.rgb);
}

TEST(Png, FailedWriteLeavesNoFile) {
  Rgb8Image img{2, 2, std::vector<std::uint8_t>(12, 7)};
  const std::string path = temp_path("no_such_folder/out.png");
  auto st = write_png(path, img);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().find("out.png"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path));
  // An inconsistent image is refused before anything is written.
  Rgb8Image bad{4, 4, std::vector<std::uint8_t>(5, 0)};
  EXPECT_FALSE(write_png(temp_path("bad.png"), bad).ok());
  EXPECT_FALSE(std::filesystem::exists(temp_path("bad.png")));
}

TEST(Png, ReadingGarbageNamesTheFile) {
  const std::string path = temp_path("garbage.png");
  std::ofstream(path) << "not a png";
  auto r = read_png(path);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("garbage.png"), std::string::npos);
}

}  // namespace
}  // namespace rvx
