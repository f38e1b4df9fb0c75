#pragma once
// Shared by the tests: golden-image comparison with a tolerance, and a scratch folder per test.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/image.h"
#include "scene/volume.h"

namespace rvx {

// Compares with testdata/golden/NAME: at most 0.1% of pixels may differ by more than 2 of 255
// in some channel, and none by more than 24 (compilers may round a few samples differently).
// With RVX_UPDATE_GOLDEN=1 in the environment it writes the baseline instead.
void expect_matches_golden(const Image& image, const std::string& name);

namespace test {

// A loaded volume's bricks (built by its reader while reading) are there, describe it, and are
// bit for bit those built from its voxels afterwards.
void expect_bricks_as_rebuilt(const Volume& v);

// xorshift32: random test inputs that are the same on every run and platform.
struct XorShift32 {
  std::uint32_t state;
  std::uint32_t operator()() {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return state;
  }
};

// The whole file as it is (binary); empty when it cannot be read.
std::string read_file(const std::string& path);

// A fresh, empty folder for the running test, removed with this object. Its name holds `prefix`,
// the test's name and the process id: ctest runs tests in parallel processes.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& prefix);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::string str() const { return path_.string(); }
  // The path of `name` in the folder.
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  // Writes `content` as it is (binary) to `name` in the folder; returns its path.
  std::string write(const std::string& name, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

}  // namespace test
}  // namespace rvx
