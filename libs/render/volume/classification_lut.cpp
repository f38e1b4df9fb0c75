#include "render/volume/classification_lut.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace rvx {

ClassificationLut::ClassificationLut(const TransferFunction& tf, double step_mm, int size) {
  const double first = tf.points.empty() ? 0.0 : tf.points.front().value;
  const double last = tf.points.empty() ? 1.0 : tf.points.back().value;
  const double span = std::max(last - first, 1e-9);
  lo = float(first);
  scale = float((size - 1) / span);
  rgba_step.assign(std::size_t(size) + 1, glm::vec4(0.f));  // the last: NaN's transparent entry
  last_index = float(size - 1);
  const double exponent = step_mm / tf.opacity_unit_distance_mm;
  for (int i = 0; i < size; ++i) {
    glm::vec4 c = tf.evaluate(first + span * i / (size - 1));
    const double a = double(c.a);
    c.a = float(1.0 - std::pow(1.0 - a, exponent));
    // Opacity 0 exactly where the table's is (a tiny opacity must not round to 0 here): the
    // empty-space map and the pre-integrated table agree on which entries are transparent.
    if (a > 0.0 && !(c.a > 0.f)) c.a = std::numeric_limits<float>::denorm_min();
    rgba_step[std::size_t(i)] = c;
  }
  sub_t4.resize(rgba_step.size());
  sub_t8.resize(rgba_step.size());
  for (std::size_t i = 0; i < rgba_step.size(); ++i) {
    sub_t4[i] = std::sqrt(std::sqrt(1.f - rgba_step[i].a));
    sub_t8[i] = std::sqrt(sub_t4[i]);
  }
  // Pieces by control-point interval (the count of control points at or below the value),
  // consecutive faint intervals merged into one (kFaintPieceOpacity).
  const std::size_t n = tf.points.size();
  auto step_opacity = [&](std::size_t i) { return 1.0 - std::pow(1.0 - double(tf.points[i].rgba.a), exponent); };
  auto faint = [&](std::size_t interval) {  // interval i: between points i - 1 and i (0, n: the ends)
    if (n == 0) return true;
    double a = 0.0;
    if (interval > 0) a = std::max(a, step_opacity(interval - 1));
    if (interval < n) a = std::max(a, step_opacity(interval));
    return a < kFaintPieceOpacity;
  };
  std::vector<std::uint16_t> merged(n + 1, 0);
  for (std::size_t i = 1; i <= n; ++i)
    merged[i] = std::uint16_t(std::min<std::size_t>(faint(i) && faint(i - 1) ? merged[i - 1] : merged[i - 1] + 1u, 0xffff));
  piece.assign(std::size_t(size) + 1, 0);
  std::size_t below = 0;
  for (int i = 0; i < size; ++i) {
    const double v = first + span * i / (size - 1);
    while (below < n && tf.points[below].value <= v) ++below;
    piece[std::size_t(i)] = merged[below];
  }
  opaque_before.assign(std::size_t(size) + 2, 0);
  for (int i = 0; i <= size; ++i)
    opaque_before[std::size_t(i) + 1] = opaque_before[std::size_t(i)] + (rgba_step[std::size_t(i)].a > 0.f);
}

std::uint64_t ClassificationLut::transparency_key() const {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint64_t x) { h = (h ^ x) * 1099511628211ull; };
  std::uint32_t bits;
  std::memcpy(&bits, &lo, 4);
  mix(bits);
  std::memcpy(&bits, &scale, 4);
  mix(bits);
  mix(rgba_step.size());
  for (const auto& c : rgba_step) mix(c.a > 0.f);
  return h;
}

}  // namespace rvx
