#pragma once
// A rectangle of pixels: the projected bounds that get rays, a tile, a face's rectangle.
namespace rvx {

// Inclusive pixel range [x0, x1] x [y0, y1]; empty when x0 > x1 or y0 > y1.
struct PixelRect {
  int x0 = 1, y0 = 1, x1 = 0, y1 = 0;
  bool empty() const { return x0 > x1 || y0 > y1; }
  bool contains(int x, int y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

}  // namespace rvx
