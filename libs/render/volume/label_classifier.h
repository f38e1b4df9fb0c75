#pragma once
// Classification of a segmented volume, baked for one sample step, and the per-sample lookup.
//
// Boundaries: each label's indicator mask is interpolated trilinearly, and a sample's colour is
// the mask-weighted blend of the classifications of the labels around it:
//   alpha = sum_l m_l(p) alpha_l(v(p)),  rgb = sum_l m_l(p) alpha_l rgb_l / alpha.
// The result is continuous in p (no voxel staircase), a visible structure fades out over one
// voxel at its half-voxel boundary, and where the 8 surrounding labels agree (almost
// everywhere) it costs one lookup. See docs/classification.md, "Segmentation-based rendering".
#include <cstdint>
#include <vector>

#include "render/volume/classification_lut.h"
#include "render/volume/volume_sampler.h"
#include "scene/label_volume.h"

namespace rvx {

struct LabelClass {
  const ClassificationLut* lut = nullptr;  // own or scene table; null: `constant`
  glm::vec4 constant{0.f};                 // rgb, opacity per step; zero when hidden
};

struct LabelClassification {
  std::vector<ClassificationLut> own;  // the labels' own tables (addresses stay put)
  std::vector<LabelClass> classes;     // by label value; values past the end are hidden

  LabelClassification() = default;
  LabelClassification(const LabelClassification&) = delete;  // `classes` points into `own`
  LabelClassification& operator=(const LabelClassification&) = delete;
  LabelClassification(LabelClassification&&) = default;
  LabelClassification& operator=(LabelClassification&&) = default;

  // Label `l` is transparent for every intensity in [vlo, vhi].
  bool transparent(Label l, float vlo, float vhi) const;
  std::uint64_t transparency_key() const;
};

// `scene_lut` must outlive the result (labels with "tf": "scene" point at it).
LabelClassification make_label_classification(const LabelTable& table, const ClassificationLut& scene_lut,
                                              double step_mm);

// Per-sample view: labels on the intensity grid, same cells.
struct LabelLookup {
  const Label* labels = nullptr;
  const LabelClass* classes = nullptr;
  std::uint32_t count = 0;

  glm::vec4 classify_label(Label l, float value) const {
    if (l >= count) return glm::vec4(0.f);
    const LabelClass& c = classes[l];
    return c.lut ? c.lut->lookup(value) : c.constant;
  }

  glm::vec4 classify(const CellLocator& g, const SampleCell& cell, float value) const {
    const Label* b = labels + cell.base;
    const Label l[8] = {b[0], b[g.di], b[g.dj], b[g.dj + g.di],
                        b[g.dk], b[g.dk + g.di], b[g.dk + g.dj], b[g.dk + g.dj + g.di]};
    if (l[0] == l[1] && l[0] == l[2] && l[0] == l[3] && l[0] == l[4] && l[0] == l[5] && l[0] == l[6] &&
        l[0] == l[7])
      return classify_label(l[0], value);
    const float fx = cell.fx, fy = cell.fy, fz = cell.fz;
    const float w[8] = {(1 - fx) * (1 - fy) * (1 - fz), fx * (1 - fy) * (1 - fz),
                        (1 - fx) * fy * (1 - fz),       fx * fy * (1 - fz),
                        (1 - fx) * (1 - fy) * fz,       fx * (1 - fy) * fz,
                        (1 - fx) * fy * fz,             fx * fy * fz};
    glm::vec3 rgb(0.f);
    float a = 0.f;
    for (int c = 0; c < 8; ++c) {
      const glm::vec4 x = classify_label(l[c], value);
      const float wa = w[c] * x.a;
      a += wa;
      rgb += wa * glm::vec3(x);
    }
    return a > 0.f ? glm::vec4(rgb / a, a) : glm::vec4(0.f);
  }
};

}  // namespace rvx
