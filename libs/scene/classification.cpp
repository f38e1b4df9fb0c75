#include "scene/classification.h"

#include "scene/histogram.h"
#include "scene/volume.h"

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

namespace {
bool looks_like_ct(double lo, double hi, const std::string& modality) {
  return modality == "CT" || (lo <= -900.0 && hi >= 300.0);
}
}  // namespace

TransferFunction default_transfer_function(double lo, double hi, const std::string& modality) {
  TransferFunction tf;
  tf.opacity_unit_distance_mm = 1.0;
  if (looks_like_ct(lo, hi, modality)) {
    tf.points = {{-1000.0, {0.f, 0.f, 0.f, 0.f}},  {-300.0, {0.f, 0.f, 0.f, 0.f}},
                 {-100.0, {0.85f, 0.6f, 0.45f, 0.02f}}, {60.0, {0.8f, 0.4f, 0.35f, 0.04f}},
                 {200.0, {0.9f, 0.85f, 0.7f, 0.1f}},  {1000.0, {1.f, 1.f, 0.95f, 0.6f}}};
    return tf;
  }
  const double range = std::max(hi - lo, 1e-6);
  tf.points = {{lo, {0.f, 0.f, 0.f, 0.f}},
               {lo + 0.2 * range, {0.f, 0.f, 0.f, 0.f}},
               {lo + 0.5 * range, {0.9f, 0.75f, 0.6f, 0.05f}},
               {lo + range, {1.f, 1.f, 1.f, 0.3f}}};  // not `hi`: a constant volume stays sorted
  return tf;
}

TransferFunction default_transfer_function(const Volume& volume) {
  const auto [lo, hi] = volume.value_range();
  if (looks_like_ct(lo, hi, volume.modality) || !(hi > lo)) return default_transfer_function(lo, hi, volume.modality);
  const Histogram h = volume_histogram(volume, 1024);
  const std::size_t first = otsu_threshold_bin(h);
  const double threshold = h.bin_start(first);
  const double median = h.percentile(0.5, first);
  const double top = h.percentile(0.995, first);
  if (!(threshold < median && median < top)) return default_transfer_function(lo, hi, volume.modality);
  TransferFunction tf;
  tf.opacity_unit_distance_mm = 1.0;
  if (lo < threshold) tf.points.push_back({lo, {0.f, 0.f, 0.f, 0.f}});
  tf.points.push_back({threshold, {0.9f, 0.75f, 0.6f, 0.f}});
  tf.points.push_back({median, {0.9f, 0.75f, 0.6f, 0.05f}});
  tf.points.push_back({top, {1.f, 1.f, 1.f, 0.3f}});
  return tf;
}

}  // namespace rvx

namespace rvx {
namespace {

template <class P, class Get>
auto interpolate_points(const std::vector<P>& pts, double v, Get get) {
  if (v <= pts.front().value) return get(pts.front());
  if (v >= pts.back().value) return get(pts.back());
  auto hi = std::upper_bound(pts.begin(), pts.end(), v,
                             [](double x, const P& p) { return x < p.value; });
  auto lo = hi - 1;
  const double span = hi->value - lo->value;
  const float f = span > 0.0 ? float((v - lo->value) / span) : 1.f;
  return get(*lo) + (get(*hi) - get(*lo)) * f;
}

struct Preset {
  const char* name;
  bool relative;  // values are fractions of the volume's range
  std::vector<ControlPoint> points;
};

const std::vector<Preset>& presets() {
  // Opacities per 1 mm. CT values from the usual HU ranges (fat -100, soft tissue 20..80,
  // contrast vessels 200..400, cancellous bone 300..700, cortical bone >1000).
  static const std::vector<Preset> all = {
      {"ct-bone", false,
       {{150.0, {0.9f, 0.8f, 0.7f, 0.f}}, {300.0, {0.93f, 0.85f, 0.75f, 0.12f}},
        {700.0, {0.98f, 0.95f, 0.88f, 0.5f}}, {1500.0, {1.f, 1.f, 1.f, 0.9f}}}},
      {"ct-soft-tissue", false,
       {{-300.0, {0.f, 0.f, 0.f, 0.f}}, {-100.0, {0.9f, 0.8f, 0.45f, 0.01f}},
        {20.0, {0.8f, 0.35f, 0.3f, 0.03f}}, {80.0, {0.9f, 0.45f, 0.4f, 0.08f}},
        {300.0, {1.f, 0.9f, 0.8f, 0.2f}}, {1000.0, {1.f, 1.f, 1.f, 0.4f}}}},
      {"ct-skin", false,
       {{-500.0, {0.93f, 0.72f, 0.6f, 0.f}}, {-300.0, {0.93f, 0.72f, 0.6f, 0.3f}},
        {-100.0, {0.93f, 0.75f, 0.65f, 0.9f}}}},
      {"ct-lung", false,
       {{-1000.0, {0.f, 0.f, 0.f, 0.f}}, {-900.0, {0.9f, 0.6f, 0.6f, 0.f}},
        {-700.0, {0.9f, 0.6f, 0.6f, 0.02f}}, {-400.0, {0.9f, 0.5f, 0.5f, 0.f}},
        {0.0, {0.8f, 0.2f, 0.2f, 0.f}}, {100.0, {0.85f, 0.2f, 0.2f, 0.3f}},
        {1000.0, {1.f, 1.f, 1.f, 0.3f}}}},
      {"ct-vessels", false,
       {{100.0, {0.8f, 0.1f, 0.1f, 0.f}}, {200.0, {0.9f, 0.2f, 0.15f, 0.3f}},
        {400.0, {1.f, 0.6f, 0.5f, 0.6f}}, {1000.0, {1.f, 1.f, 1.f, 0.8f}}}},
      // T1 MR of a (skull-stripped) brain: CSF transparent, the grey-matter cortex a pink surface
      // over cream white matter.
      {"mr-brain", true,
       {{0.3, {0.f, 0.f, 0.f, 0.f}}, {0.5, {0.7f, 0.4f, 0.35f, 0.03f}},
        {0.65, {0.88f, 0.58f, 0.52f, 0.12f}}, {0.85, {0.96f, 0.9f, 0.82f, 0.3f}},
        {1.0, {1.f, 1.f, 0.95f, 0.4f}}}},
      // T1 MR with scalp: the outer surface only.
      {"mr-skin", true,
       {{0.08, {0.93f, 0.72f, 0.6f, 0.f}}, {0.2, {0.93f, 0.75f, 0.65f, 0.8f}},
        {1.0, {0.95f, 0.85f, 0.8f, 0.9f}}}},
  };
  return all;
}

}  // namespace

TransferFunction merge_color_opacity(std::vector<ColorPoint> color, std::vector<OpacityPoint> opacity,
                                     double opacity_unit_distance_mm) {
  TransferFunction tf;
  tf.opacity_unit_distance_mm = opacity_unit_distance_mm;
  if (color.empty() && opacity.empty()) return tf;
  auto by_value = [](const auto& a, const auto& b) { return a.value < b.value; };
  std::stable_sort(color.begin(), color.end(), by_value);
  std::stable_sort(opacity.begin(), opacity.end(), by_value);
  std::vector<double> values;
  for (const auto& c : color) values.push_back(c.value);
  for (const auto& o : opacity) values.push_back(o.value);
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  for (double v : values) {
    const glm::vec3 rgb = color.empty() ? glm::vec3(1.f)
                                        : interpolate_points(color, v, [](const ColorPoint& p) { return p.rgb; });
    const float a = opacity.empty() ? 0.f
                                    : interpolate_points(opacity, v, [](const OpacityPoint& p) { return p.alpha; });
    tf.points.push_back({v, glm::vec4(rgb, a)});
  }
  return tf;
}

TransferFunction apply_window_level(const TransferFunction& tf, std::optional<double> window,
                                    std::optional<double> level) {
  if (tf.points.empty() || (!window && !level)) return tf;
  const double first = tf.points.front().value, last = tf.points.back().value;
  const double w0 = last - first, c0 = 0.5 * (first + last);
  const double w = window ? *window : w0, c = level ? *level : c0;
  TransferFunction out = tf;
  for (auto& p : out.points)
    p.value = w0 > 0.0 ? c + (p.value - c0) * (w / w0) : c;  // a one-value table just moves
  return out;
}

TransferFunction greyscale_ramp(double window, double level) {
  TransferFunction tf;
  tf.opacity_unit_distance_mm = 1.0;
  const double half = 0.5 * std::max(window, 1e-6);
  tf.points = {{level - half, {0.f, 0.f, 0.f, 0.f}}, {level + half, {1.f, 1.f, 1.f, 1.f}}};
  return tf;
}

std::optional<TransferFunction> preset_transfer_function(const std::string& name, double lo, double hi) {
  for (const auto& p : presets()) {
    if (name != p.name) continue;
    TransferFunction tf;
    tf.opacity_unit_distance_mm = 1.0;
    tf.points = p.points;
    if (p.relative) {
      const double range = std::max(hi - lo, 1e-6);
      for (auto& cp : tf.points) cp.value = lo + cp.value * range;
    }
    return tf;
  }
  return std::nullopt;
}

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& p : presets()) n.push_back(p.name);
    return n;
  }();
  return names;
}

}  // namespace rvx
