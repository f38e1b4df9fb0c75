#include "test_support.h"

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <variant>
#include <fstream>
#include <sstream>

#include "io/png.h"
#include "scene/volume_bricks.h"

namespace rvx {

void expect_matches_golden(const Image& image, const std::string& name) {
  const std::string path = std::string(RVX_TESTDATA_DIR) + "/golden/" + name;
  const Rgb8Image got{image.width, image.height, image.to_rgb8()};
  if (std::getenv("RVX_UPDATE_GOLDEN")) {
    ASSERT_TRUE(write_png(path, got).ok());
    return;
  }
  auto want = read_png(path);
  ASSERT_TRUE(want.ok()) << want.error();
  ASSERT_EQ(want->width, got.width);
  ASSERT_EQ(want->height, got.height);
  const ImageDifference d = compare_rgb8(got.rgb, want->rgb, 2);
  const std::size_t pixels = std::size_t(got.width) * got.height;
  EXPECT_LE(d.pixels_over, pixels / 1000) << name << ": max diff " << d.max_abs << ", rmse " << d.rmse;
  EXPECT_LE(d.max_abs, 24) << name;
  if (d.pixels_over > pixels / 1000 || d.max_abs > 24) {
    const std::string out = std::string(::testing::TempDir()) + "/actual_" + name;
    (void)write_png(out, got);
    ADD_FAILURE() << "actual image written to " << out;
  }
}

namespace test {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ScratchDir::ScratchDir(const std::string& prefix) {
  std::string name = prefix;
  if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info())
    name += std::string("_") + info->test_suite_name() + "_" + info->name();
  std::replace(name.begin(), name.end(), '/', '_');  // parameterised tests: "Suite/Name/0"
  path_ = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::string ScratchDir::write(const std::string& name, const std::string& content) const {
  const std::string p = *this / name;
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

void expect_bricks_as_rebuilt(const Volume& v) {
  ASSERT_TRUE(v.bricks);
  ASSERT_TRUE(v.bricks->describe(v));
  const VolumeBricks again = build_volume_bricks(v);
  ASSERT_EQ(v.bricks->count, again.count);
  std::visit(
      [&](const auto& lo) {
        using T = typename std::decay_t<decltype(lo)>::value_type;
        const auto& hi = std::get<std::vector<T>>(v.bricks->hi);
        const auto& lo2 = std::get<std::vector<T>>(again.lo);
        const auto& hi2 = std::get<std::vector<T>>(again.hi);
        ASSERT_EQ(lo.size(), lo2.size());
        ASSERT_EQ(hi.size(), hi2.size());
        EXPECT_EQ(std::memcmp(lo.data(), lo2.data(), lo.size() * sizeof(T)), 0);
        EXPECT_EQ(std::memcmp(hi.data(), hi2.data(), hi.size() * sizeof(T)), 0);
      },
      v.bricks->lo);
}

}  // namespace test
}  // namespace rvx
