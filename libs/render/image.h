#pragma once
// The caster's output: per pixel the final colour (composited over the background) in 0..1 and
// the accumulated opacity of the scene in front of the background.
#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace rvx {

struct Image {
  int width = 0, height = 0;
  std::vector<glm::vec4> pixels;  // row-major, row 0 at the top

  Image() = default;
  Image(int w, int h, glm::vec4 fill = glm::vec4(0.f))
      : width(w), height(h), pixels(std::size_t(w) * std::size_t(h), fill) {}
  glm::vec4& at(int x, int y) { return pixels[std::size_t(y) * width + x]; }
  const glm::vec4& at(int x, int y) const { return pixels[std::size_t(y) * width + x]; }
  // 8-bit RGB, rounded; what PNG and DICOM writers store.
  std::vector<std::uint8_t> to_rgb8() const;
};

// One colour channel in 0..1 as the 8-bit value to_rgb8 stores (rounded, clamped): for a client
// converting part of an image (a finished tile) exactly as the whole.
std::uint8_t to_channel8(float v);

// Per-channel differences of two images of the same size, in 8-bit steps.
struct ImageDifference {
  int max_abs = 0;               // largest channel difference
  double rmse = 0.0;             // over all channels, in 8-bit steps
  std::size_t pixels_over = 0;   // pixels with some channel differing by more than `tolerance`
};
ImageDifference compare_rgb8(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                             int tolerance);

}  // namespace rvx
