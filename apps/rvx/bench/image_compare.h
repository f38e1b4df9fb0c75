#pragma once
// Comparing another renderer's image with ours: the error against a reference in 8-bit RGB (what
// a peer such as VTK hands back), and whether the two images lie on each other at all (no flip,
// turn or shift between them) before their errors are compared.
#include <cstdint>
#include <string>
#include <vector>

namespace rvx {

// RMSE and largest channel difference of 8-bit RGB images, in % of full scale, over the pixels
// either image shows anything in (differs from `background` there): the background, the same
// in both, would only dilute the mean.
struct ErrorPct {
  double rmse = 0.0, max = 0.0;
};
ErrorPct error_pct(const std::vector<std::uint8_t>& img, const std::vector<std::uint8_t>& ref,
                   const std::vector<std::uint8_t>& background);

// Whether `other` lies on `ours` (both w x h RGB, top row first): the RMSE of the identity, of
// the seven other flips and quarter turns of the square (quarter turns only when square), and of
// shifts by up to 2 pixels. The images agree when the plain identity with no shift is the best.
struct Alignment {
  std::string best = "identity";
  int dx = 0, dy = 0;  // the best shift: other(x + dx, y + dy) against ours(x, y)
  double rmse_identity = 0.0, rmse_next = 0.0;  // %; rmse_next: the best of the others
  bool agrees() const { return best == "identity" && dx == 0 && dy == 0; }
};
Alignment check_alignment(const std::vector<std::uint8_t>& other, const std::vector<std::uint8_t>& ours, int w, int h);

}  // namespace rvx
