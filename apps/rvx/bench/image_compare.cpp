#include "bench/image_compare.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace rvx {

ErrorPct error_pct(const std::vector<std::uint8_t>& img, const std::vector<std::uint8_t>& ref,
                   const std::vector<std::uint8_t>& background) {
  double sum = 0.0;
  int worst = 0;
  std::size_t n = 0;
  for (std::size_t p = 0; p + 2 < ref.size(); p += 3) {
    const bool shown = img[p] != background[0] || img[p + 1] != background[1] || img[p + 2] != background[2] ||
                       ref[p] != background[0] || ref[p + 1] != background[1] || ref[p + 2] != background[2];
    if (!shown) continue;
    for (int c = 0; c < 3; ++c) {
      const int d = int(img[p + std::size_t(c)]) - int(ref[p + std::size_t(c)]);
      sum += double(d * d);
      worst = std::max(worst, std::abs(d));
    }
    n += 3;
  }
  return {n ? 100.0 * std::sqrt(sum / double(n)) / 255.0 : 0.0, 100.0 * worst / 255.0};
}

Alignment check_alignment(const std::vector<std::uint8_t>& other, const std::vector<std::uint8_t>& ours, int w, int h) {
  struct T {
    const char* name;
    int m[6];  // x' = m0 x + m1 y + m2 (w-1), y' = m3 x + m4 y + m5 (h-1)
  };
  const std::vector<T> transforms = {{"identity", {1, 0, 0, 0, 1, 0}},      {"mirror x", {-1, 0, 1, 0, 1, 0}},
                                     {"mirror y", {1, 0, 0, 0, -1, 1}},     {"turn 180", {-1, 0, 1, 0, -1, 1}},
                                     {"transpose", {0, 1, 0, 1, 0, 0}},     {"turn 90", {0, -1, 1, 1, 0, 0}},
                                     {"turn 270", {0, 1, 0, -1, 0, 1}},     {"anti-transpose", {0, -1, 1, -1, 0, 1}}};
  auto rmse = [&](auto map) {
    double sum = 0.0;
    std::size_t n = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        int sx, sy;
        if (!map(x, y, sx, sy)) continue;
        const std::size_t a = (std::size_t(sy) * std::size_t(w) + std::size_t(sx)) * 3;
        const std::size_t b = (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3;
        for (int c = 0; c < 3; ++c) {
          const double d = double(other[a + std::size_t(c)]) - double(ours[b + std::size_t(c)]);
          sum += d * d;
        }
        n += 3;
      }
    return n ? 100.0 * std::sqrt(sum / double(n)) / 255.0 : 0.0;
  };
  Alignment al;
  al.rmse_identity = rmse([&](int x, int y, int& sx, int& sy) { return sx = x, sy = y, true; });
  double best = al.rmse_identity;
  al.rmse_next = 1e300;
  auto consider = [&](double e, const std::string& name, int dx, int dy) {
    al.rmse_next = std::min(al.rmse_next, e);
    if (e < best) {
      best = e;
      al.best = name;
      al.dx = dx;
      al.dy = dy;
    }
  };
  for (std::size_t t = 1; t < transforms.size(); ++t) {
    const int* m = transforms[t].m;
    if ((m[1] != 0) && w != h) continue;  // quarter turns need a square
    consider(rmse([&](int x, int y, int& sx, int& sy) {
               sx = m[0] * x + m[1] * y + m[2] * (w - 1);
               sy = m[3] * x + m[4] * y + m[5] * (h - 1);
               return sx >= 0 && sx < w && sy >= 0 && sy < h;
             }),
             transforms[t].name, 0, 0);
  }
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      if (dx == 0 && dy == 0) continue;
      consider(rmse([&](int x, int y, int& sx, int& sy) {
                 sx = x + dx;
                 sy = y + dy;
                 return sx >= 0 && sx < w && sy >= 0 && sy < h;
               }),
               "identity", dx, dy);
    }
  return al;
}

}  // namespace rvx
