#pragma once
// Classification: scalar value -> colour and opacity, piecewise linear between control points.
// Opacity is that of `opacity_unit_distance_mm` of material, so the image does not depend on the
// sample step beyond sampling error: a step s gets alpha = 1 - (1 - a)^(s / unit).
#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace rvx {

struct ControlPoint {
  double value = 0.0;
  glm::vec4 rgba{0.f};  // colour 0..1, opacity per unit distance 0..1
};

struct TransferFunction {
  std::vector<ControlPoint> points;  // sorted by value
  double opacity_unit_distance_mm = 1.0;

  // Clamped to the end points outside their range; transparent black when empty.
  glm::vec4 evaluate(double value) const;
  std::string validate() const;
};

// A sensible table for a volume whose values span [lo, hi] when the user gives none:
// for CT (HU) soft tissue faint, bone white; otherwise a ramp over the upper part of the range.
TransferFunction default_transfer_function(double lo, double hi, const std::string& modality);

}  // namespace rvx
