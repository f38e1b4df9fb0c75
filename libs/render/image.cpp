#include "render/image.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace rvx {

std::uint8_t to_channel8(float v) { return std::uint8_t(std::lround(std::clamp(v, 0.f, 1.f) * 255.f)); }

std::vector<std::uint8_t> Image::to_rgb8() const {
  std::vector<std::uint8_t> out(pixels.size() * 3);
  for (std::size_t i = 0; i < pixels.size(); ++i)
    for (int c = 0; c < 3; ++c) out[3 * i + c] = to_channel8(pixels[i][c]);
  return out;
}

ImageDifference compare_rgb8(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b,
                             int tolerance) {
  ImageDifference d;
  if (a.size() != b.size() || a.empty()) {
    d.max_abs = 255;
    d.rmse = 255.0;
    d.pixels_over = std::max(a.size(), b.size()) / 3;
    return d;
  }
  double sum_sq = 0.0;
  for (std::size_t p = 0; p < a.size(); p += 3) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int diff = std::abs(int(a[p + c]) - int(b[p + c]));
      worst = std::max(worst, diff);
      sum_sq += double(diff) * diff;
    }
    d.max_abs = std::max(d.max_abs, worst);
    if (worst > tolerance) ++d.pixels_over;
  }
  d.rmse = std::sqrt(sum_sq / double(a.size()));
  return d;
}

}  // namespace rvx
