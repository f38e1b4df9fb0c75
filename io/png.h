#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene/result.h"

namespace rvx {

struct Rgb8Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, row 0 at the top
};

// Writes 8-bit RGB; the file appears only when complete.
Status write_png(const std::string& path, const Rgb8Image& image);
// Encodes straight into `file` (a temporary of write_atomically / write_together); messages
// name `name`.
Status write_png_file(const std::string& file, const Rgb8Image& image, const std::string& name);
Result<Rgb8Image> read_png(const std::string& path);

}  // namespace rvx
