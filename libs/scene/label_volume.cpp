#include "scene/label_volume.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace rvx {

const LabelInfo* LabelTable::find(Label value) const {
  for (const auto& l : labels)
    if (l.value == value) return &l;
  return nullptr;
}

LabelInfo* LabelTable::find(Label value) {
  return const_cast<LabelInfo*>(static_cast<const LabelTable*>(this)->find(value));
}

std::string LabelTable::validate() const {
  std::ostringstream why;
  if (!(opacity_unit_distance_mm > 0.0) || !std::isfinite(opacity_unit_distance_mm))
    return "label table: opacity_unit_distance_mm must be positive";
  std::vector<Label> seen;
  for (const auto& l : labels) {
    for (int c = 0; c < 4; ++c)
      if (!(l.rgba[c] >= 0.f && l.rgba[c] <= 1.f)) {
        why << "label " << l.value << " has an rgba component outside 0..1";
        return why.str();
      }
    if (l.transfer_function)
      if (auto w = l.transfer_function->validate(); !w.empty()) {
        why << "label " << l.value << ": " << w;
        return why.str();
      }
    seen.push_back(l.value);
  }
  std::sort(seen.begin(), seen.end());
  if (auto d = std::adjacent_find(seen.begin(), seen.end()); d != seen.end()) {
    why << "label " << *d << " is listed twice";
    return why.str();
  }
  return {};
}

LabelTable default_label_table(const std::vector<Label>& values, float alpha) {
  LabelTable t;
  int n = 0;
  for (Label v : values) {
    if (v == 0) continue;
    // Golden-angle hue steps keep neighbouring label numbers apart in colour.
    const float h = std::fmod(0.61803399f * float(n++), 1.f) * 6.f;
    const float x = 1.f - std::abs(std::fmod(h, 2.f) - 1.f);
    glm::vec3 rgb = h < 1 ? glm::vec3(1, x, 0) : h < 2 ? glm::vec3(x, 1, 0) : h < 3 ? glm::vec3(0, 1, x)
                  : h < 4 ? glm::vec3(0, x, 1) : h < 5 ? glm::vec3(x, 0, 1) : glm::vec3(1, 0, x);
    rgb = 0.25f + 0.75f * rgb;
    t.labels.push_back({v, "label " + std::to_string(v), glm::vec4(rgb, alpha), true, std::nullopt, false});
  }
  return t;
}

std::vector<Label> LabelVolume::values_present() const {
  std::vector<bool> seen(65536, false);
  for (Label l : labels) seen[l] = true;
  std::vector<Label> out;
  for (std::size_t v = 0; v < seen.size(); ++v)
    if (seen[v]) out.push_back(Label(v));
  return out;
}

std::string LabelVolume::validate() const {
  if (auto why = geometry.validate(); !why.empty()) return "label volume: " + why;
  if (labels.size() != geometry.voxel_count())
    return "label volume: voxel count does not match its dimensions";
  return table.validate();
}

bool same_grid(const VolumeGeometry& a, const VolumeGeometry& b) {
  if (a.dims != b.dims) return false;
  const glm::dmat4 ma = a.index_to_world_matrix(), mb = b.index_to_world_matrix();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r)
      if (std::abs(ma[c][r] - mb[c][r]) > 1e-4) return false;
  return true;
}

LabelVolume resample_labels(const LabelVolume& src, const VolumeGeometry& target) {
  LabelVolume out;
  out.geometry = target;
  out.table = src.table;
  if (same_grid(src.geometry, target)) {
    out.labels = src.labels;
    return out;
  }
  out.labels.assign(target.voxel_count(), 0);
  // target index -> source index is affine: step along i by one column of the matrix.
  const glm::dmat4 m = src.geometry.world_to_index_matrix() * target.index_to_world_matrix();
  const glm::ivec3 n = src.geometry.dims;
  for (int k = 0; k < target.dims.z; ++k)
    for (int j = 0; j < target.dims.y; ++j)
      for (int i = 0; i < target.dims.x; ++i) {
        const glm::dvec3 s = glm::dvec3(m * glm::dvec4(i, j, k, 1.0));
        const int si = int(std::floor(s.x + 0.5)), sj = int(std::floor(s.y + 0.5)),
                  sk = int(std::floor(s.z + 0.5));
        if (si < 0 || sj < 0 || sk < 0 || si >= n.x || sj >= n.y || sk >= n.z) continue;
        out.labels[target.linear_index(i, j, k)] = src.at(si, sj, sk);
      }
  return out;
}

}  // namespace rvx
