#include "scene/classification.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rvx {

glm::vec4 TransferFunction::evaluate(double value) const {
  if (points.empty()) return glm::vec4(0.f);
  if (value <= points.front().value) return points.front().rgba;
  if (value >= points.back().value) return points.back().rgba;
  auto hi = std::upper_bound(points.begin(), points.end(), value,
                             [](double v, const ControlPoint& p) { return v < p.value; });
  auto lo = hi - 1;
  const double span = hi->value - lo->value;
  const float f = span > 0.0 ? float((value - lo->value) / span) : 1.f;
  return lo->rgba + (hi->rgba - lo->rgba) * f;
}

std::string TransferFunction::validate() const {
  std::ostringstream why;
  if (points.empty()) return "classification table has no points";
  if (!(opacity_unit_distance_mm > 0.0) || !std::isfinite(opacity_unit_distance_mm))
    return "opacity_unit_distance_mm must be positive";
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].value)) {
      why << "point " << i << " has a non-finite value";
      return why.str();
    }
    if (i > 0 && points[i].value < points[i - 1].value) {
      why << "points must be sorted by value (point " << i << ")";
      return why.str();
    }
    for (int c = 0; c < 4; ++c)
      if (!(points[i].rgba[c] >= 0.f && points[i].rgba[c] <= 1.f)) {
        why << "point " << i << " has an rgba component outside 0..1";
        return why.str();
      }
  }
  return {};
}

TransferFunction default_transfer_function(double lo, double hi, const std::string& modality) {
  TransferFunction tf;
  tf.opacity_unit_distance_mm = 1.0;
  if (modality == "CT" || (lo <= -900.0 && hi >= 300.0)) {
    tf.points = {{-1000.0, {0.f, 0.f, 0.f, 0.f}},  {-300.0, {0.f, 0.f, 0.f, 0.f}},
                 {-100.0, {0.85f, 0.6f, 0.45f, 0.02f}}, {60.0, {0.8f, 0.4f, 0.35f, 0.04f}},
                 {200.0, {0.9f, 0.85f, 0.7f, 0.1f}},  {1000.0, {1.f, 1.f, 0.95f, 0.6f}}};
    return tf;
  }
  const double range = std::max(hi - lo, 1e-6);
  tf.points = {{lo, {0.f, 0.f, 0.f, 0.f}},
               {lo + 0.2 * range, {0.f, 0.f, 0.f, 0.f}},
               {lo + 0.5 * range, {0.9f, 0.75f, 0.6f, 0.05f}},
               {hi, {1.f, 1.f, 1.f, 0.3f}}};
  return tf;
}

}  // namespace rvx
