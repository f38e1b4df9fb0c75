#include "scene/orientation.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace rvx {

std::string patient_direction(const glm::dvec3& lps, DirectionLetters letters, double minor) {
  const char* positive = "LPS";
  const char* negative = "RAI";
  if (letters == DirectionLetters::dicom) {
    positive = "LPH";
    negative = "RAF";
  }
  std::array<int, 3> axes{0, 1, 2};
  std::sort(axes.begin(), axes.end(), [&](int a, int b) { return std::abs(lps[a]) > std::abs(lps[b]); });
  const double strongest = std::abs(lps[axes[0]]);
  std::string out;
  if (!(strongest > 0.0)) return out;
  for (int a : axes)
    if (std::abs(lps[a]) >= minor * strongest) out += lps[a] > 0.0 ? positive[a] : negative[a];
  return out;
}

ViewOrientation view_orientation(const Camera& camera, DirectionLetters letters) {
  const View v = make_view(camera, glm::dvec3(0.0), 1.0);
  // Screen down is -up.
  return {patient_direction(v.right, letters), patient_direction(-v.right, letters), patient_direction(v.up, letters),
          patient_direction(-v.up, letters)};
}

}  // namespace rvx
