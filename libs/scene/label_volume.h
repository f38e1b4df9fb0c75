#pragma once
// A segmentation: one integer label per voxel, placed in patient space like a Volume, and the
// table saying what each label is and how it is drawn.
//
// Rendering (see docs/classification.md, "Segmentation-based rendering"): a visible label is drawn in its own colour and opacity
// per unit distance, or, when it has its own classification table, by that table applied to the
// intensity inside it; hidden labels and labels missing from the table are transparent.
#include <glm/glm.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/classification.h"
#include "scene/volume.h"

namespace rvx {

using Label = std::uint16_t;

struct LabelInfo {
  Label value = 0;
  std::string name;
  glm::vec4 rgba{1.f, 1.f, 1.f, 0.1f};  // colour, opacity per unit distance of the table
  bool visible = true;
  // Own classification of the intensity inside the label (replaces rgba when set).
  std::optional<TransferFunction> transfer_function;
  // Classify with the scene's intensity table instead (e.g. "everything else as usual").
  bool use_scene_table = false;
  bool operator==(const LabelInfo&) const = default;
};

struct LabelTable {
  std::vector<LabelInfo> labels;  // any order; values unique
  double opacity_unit_distance_mm = 1.0;

  const LabelInfo* find(Label value) const;
  LabelInfo* find(Label value);
  std::string validate() const;
  bool operator==(const LabelTable&) const = default;
};

// Every label value in `values` (0 excluded) visible, with distinct colours (golden-angle hues)
// and opacity `alpha` per mm: what a label volume gets when no table is given.
LabelTable default_label_table(const std::vector<Label>& values, float alpha = 0.15f);

struct LabelVolume {
  VolumeGeometry geometry;
  std::vector<Label> labels;  // x fastest, as Volume
  LabelTable table;

  Label at(int i, int j, int k) const { return labels[geometry.linear_index(i, j, k)]; }
  // Sorted distinct values present.
  std::vector<Label> values_present() const;
  std::string validate() const;
};

// True when the two grids place voxels at the same world positions (within 1e-4 mm).
bool same_grid(const VolumeGeometry& a, const VolumeGeometry& b);

// The labels seen from `target`'s voxel centres: nearest label voxel by world coordinates,
// 0 outside the label grid. Labels are categories, so they are never interpolated here; the
// renderer smooths their boundaries (per-label mask interpolation) on the target grid.
LabelVolume resample_labels(const LabelVolume& labels, const VolumeGeometry& target);

}  // namespace rvx
