#pragma once
// What the panels need to know about the loaded volume, measured once on the loading thread:
// the voxels themselves go to the render controller (one copy), these stay with the model.
#include <optional>
#include <string>
#include <vector>

#include "io/scene_loader.h"
#include "scene/histogram.h"
#include "scene/label_volume.h"
#include "scene/patient_study.h"
#include "scene/volume.h"

namespace rvx::gui {

struct VolumeInfo {
  bool present = false;
  VolumeGeometry geometry;
  std::string modality;
  std::string datatype;
  double lo = 0.0, hi = 1.0;
  Histogram histogram;
  ClassificationDefaults defaults;  // the automatic table and the range presets stretch onto
  std::optional<PatientStudy> patient_study;
};

// `demo`: the embedded phantom; `from_file`: read from a file or series (its default table).
VolumeInfo measure_volume(const Volume& volume, bool demo, bool from_file);

struct LabelsInfo {
  bool present = false;
  std::vector<Label> values;  // present in the label volume, 0 excluded
};
LabelsInfo measure_labels(const LabelVolume& labels);

}  // namespace rvx::gui
