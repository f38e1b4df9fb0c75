#pragma once
// Classification: scalar value -> colour and opacity, piecewise linear between control points.
// Opacity is that of `opacity_unit_distance_mm` of material, so the image does not depend on the
// sample step beyond sampling error: a step s gets alpha = 1 - (1 - a)^(s / unit).
#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

namespace rvx {

struct ControlPoint {
  double value = 0.0;
  glm::vec4 rgba{0.f};  // colour 0..1, opacity per unit distance 0..1
  bool operator==(const ControlPoint&) const = default;
};

struct TransferFunction {
  std::vector<ControlPoint> points;  // sorted by value
  double opacity_unit_distance_mm = 1.0;

  // Clamped to the end points outside their range; transparent black when empty.
  glm::vec4 evaluate(double value) const;
  std::string validate() const;
  bool operator==(const TransferFunction&) const = default;
};

// Separate colour and opacity curves, each piecewise linear. Both are exactly one piecewise-linear
// RGBA table on the union of their values, so they are merged into `points` when read.
struct ColorPoint {
  double value = 0.0;
  glm::vec3 rgb{0.f};
};
struct OpacityPoint {
  double value = 0.0;
  float alpha = 0.f;  // per unit distance
};
// Fails (empty points) only when both lists are empty; a missing list is white / opaque-free:
// no colour points gives white, no opacity points gives opacity 0.
TransferFunction merge_color_opacity(std::vector<ColorPoint> color, std::vector<OpacityPoint> opacity,
                                     double opacity_unit_distance_mm);

// Window/level. Defined on a table: its control-point range [first, last] is stretched linearly
// onto [level - window/2, level + window/2] (colours and opacities unchanged, only where they
// sit on the scalar axis). A missing window or level keeps the table's own (last - first,
// (first + last) / 2).
TransferFunction apply_window_level(const TransferFunction& tf, std::optional<double> window,
                                    std::optional<double> level);
// The table used when a window/level is given without any table: black -> white and opacity
// 0 -> 1 per mm, linear over [level - window/2, level + window/2], clamped outside.
TransferFunction greyscale_ramp(double window, double level);

// Built-in tables by name. CT presets are in Hounsfield units; MR presets (no absolute unit)
// are defined on fractions of the volume's value range [lo, hi] and stretched onto it.
// nullopt for an unknown name.
std::optional<TransferFunction> preset_transfer_function(const std::string& name, double lo, double hi);
const std::vector<std::string>& preset_names();

// A sensible table for a volume whose values span [lo, hi] when the user gives none:
// for CT (HU) soft tissue faint, bone white; otherwise a ramp over the upper part of the range.
TransferFunction default_transfer_function(double lo, double hi, const std::string& modality);

struct Volume;
// The table a volume gets when the user gives none, so that it shows at once. CT (by modality,
// or values spanning air to bone in HU): the HU table above. Otherwise (MR, values without an
// absolute unit) from the distribution of the tissue, not from the raw range, which a few bright
// voxels stretch: the voxels above the Otsu threshold of the histogram (the background: air and
// noise) are the tissue; transparent up to the threshold, a faint warm ramp to the tissue's
// median, white at its 99.5th percentile.
TransferFunction default_transfer_function(const Volume& volume);

}  // namespace rvx
