#include "render/volume/label_classifier.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rvx {

bool LabelClassification::transparent(Label l, float vlo, float vhi) const {
  if (l >= classes.size()) return true;
  const LabelClass& c = classes[l];
  return c.lut ? c.lut->transparent(vlo, vhi) : !(c.constant.a > 0.f);
}

std::uint64_t LabelClassification::transparency_key() const {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](std::uint64_t x) { h = (h ^ x) * 1099511628211ull; };
  mix(classes.size());
  for (const auto& c : classes) {
    if (c.lut) mix(c.lut->transparency_key());
    else mix(c.constant.a > 0.f ? 1 : 2);
  }
  return h;
}

LabelClassification make_label_classification(const LabelTable& table, const ClassificationLut& scene_lut,
                                              double step_mm) {
  LabelClassification out;
  Label max_value = 0;
  std::size_t own_tables = 0;
  for (const auto& l : table.labels) {
    max_value = std::max(max_value, l.value);
    if (l.visible && l.transfer_function) ++own_tables;
  }
  out.own.reserve(own_tables);
  out.classes.assign(table.labels.empty() ? 0 : std::size_t(max_value) + 1, LabelClass{});
  const double exponent = step_mm / table.opacity_unit_distance_mm;
  for (const auto& l : table.labels) {
    LabelClass& c = out.classes[l.value];
    if (!l.visible) continue;
    if (l.use_scene_table) {
      c.lut = &scene_lut;
    } else if (l.transfer_function) {
      out.own.emplace_back(*l.transfer_function, step_mm);
      c.lut = &out.own.back();
    } else {
      c.constant = l.rgba;
      c.constant.a = float(1.0 - std::pow(1.0 - double(l.rgba.a), exponent));
    }
  }
  return out;
}

}  // namespace rvx
